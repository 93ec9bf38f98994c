// Contact forces as arrows from the contact points, scaled by magnitude (an arrow as long as
// `metresPerWeight` carries the robot's weight), and the friction pyramid of each stance
// (with a surface contact's sole), shown while the stance lasts. torq gives the points, the
// forces in world axes and the stance placements; only the drawing is done here.
import * as THREE from 'three';
import { knotAt } from './pose_track.js';

const metresPerWeight = 1.0;
const pyramidHeight = 0.12;
const forceColour = 0xd84315;
const soleMaterial = new THREE.MeshBasicMaterial({
  color: 0x1565c0, transparent: true, opacity: 0.35, side: THREE.DoubleSide, depthWrite: false,
});

/// A pyramid with its apex at the origin opening along +z, whose edges have slope mu:
/// the set |f_x| <= mu f_z, |f_y| <= mu f_z of FORMULATION.md, scaled to a height.
function pyramidGeometry(mu) {
  const radius = Math.SQRT2 * mu * pyramidHeight;  // corners on the diagonals
  const geometry = new THREE.ConeGeometry(radius, pyramidHeight, 4, 1, true, Math.PI / 4);
  geometry.rotateX(-Math.PI / 2);  // apex from +y to -z
  geometry.translate(0, 0, pyramidHeight / 2);
  return geometry;
}

export function createContacts(solution) {
  const group = new THREE.Group();
  group.name = 'contacts';
  const weight = solution.weight > 0 ? solution.weight : 1;
  const items = solution.contacts.map((contact) => {
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, forceColour);
    arrow.name = `force:${contact.frame}`;
    group.add(arrow);
    const material = new THREE.MeshBasicMaterial({
      color: 0x1e88e5, transparent: true, opacity: 0.25, side: THREE.DoubleSide, depthWrite: false,
    });
    const pyramids = contact.stances.map((stance) => {
      const mesh = new THREE.Mesh(pyramidGeometry(contact.friction), material);
      mesh.name = `pyramid:${contact.frame}`;
      mesh.position.fromArray(stance.position);
      mesh.quaternion.fromArray(stance.quaternion);
      // A surface contact's sole: the rectangle its centre of pressure must stay in.
      if (contact.sole) {
        const sole = new THREE.Mesh(new THREE.PlaneGeometry(contact.sole[0], contact.sole[1]), soleMaterial);
        sole.name = `sole:${contact.frame}`;
        mesh.add(sole);
      }
      group.add(mesh);
      return { mesh, stance };
    });
    return { contact, arrow, pyramids };
  });

  const direction = new THREE.Vector3();
  const setTime = (time) => {
    const { knot } = knotAt(solution.times, time);
    for (const { contact, arrow, pyramids } of items) {
      // Forces live on the intervals: none at the last knot.
      const force = contact.forces[Math.min(knot, contact.forces.length - 1)];
      direction.fromArray(force);
      const magnitude = knot < contact.forces.length ? direction.length() : 0;
      arrow.visible = magnitude > 1e-3 * weight;
      if (arrow.visible) {
        arrow.position.fromArray(contact.positions[knot]);
        arrow.setDirection(direction.normalize());
        const length = metresPerWeight * magnitude / weight;
        arrow.setLength(length, Math.min(0.05, 0.3 * length), Math.min(0.03, 0.2 * length));
      }
      for (const { mesh, stance } of pyramids)
        mesh.visible = knot >= stance.first_knot && knot <= stance.last_knot;
    }
  };
  return { group, setTime };
}
