// Poses sampled at the knots, read at any time between them. Between two knots the position
// is interpolated linearly and the orientation spherically: only to draw smoothly, never as
// the robot's kinematics (torq computed each knot's pose).
import * as THREE from 'three';

/// The knot interval of `time` and the fraction of the way through it.
export function knotAt(times, time) {
  const last = times.length - 1;
  if (time <= times[0]) return { knot: 0, fraction: 0 };
  if (time >= times[last]) return { knot: last, fraction: 0 };
  let low = 0;
  let high = last;
  while (high - low > 1) {
    const middle = (low + high) >> 1;
    if (times[middle] <= time) low = middle;
    else high = middle;
  }
  return { knot: low, fraction: (time - times[low]) / (times[high] - times[low]) };
}

const qa = new THREE.Quaternion();
const qb = new THREE.Quaternion();

/// Sets `object`'s placement from pose rows [x, y, z, qx, qy, qz, qw] at `offset` of each
/// knot's row, at a time given by knotAt.
export function placeAt(object, rows, offset, { knot, fraction }) {
  const a = rows[knot];
  const b = rows[Math.min(knot + 1, rows.length - 1)];
  const s = fraction;
  object.position.set(
    a[offset] + s * (b[offset] - a[offset]),
    a[offset + 1] + s * (b[offset + 1] - a[offset + 1]),
    a[offset + 2] + s * (b[offset + 2] - a[offset + 2]),
  );
  qa.set(a[offset + 3], a[offset + 4], a[offset + 5], a[offset + 6]);
  qb.set(b[offset + 3], b[offset + 4], b[offset + 5], b[offset + 6]);
  object.quaternion.slerpQuaternions(qa, qb, s);
}
