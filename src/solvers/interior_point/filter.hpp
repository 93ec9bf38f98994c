#pragma once
// The filter of the line search (Waechter and Biegler 2006, section 2.3; internal to the
// solver): pairs of constraint violation theta and barrier objective phi that a trial point
// must improve on in one of the two, each entry already shifted by the margins.
#include <vector>

namespace torq::detail {

class Filter {
 public:
  void clear() { entries_.clear(); }
  /// Whether (theta, phi) is not dominated by any entry.
  bool acceptable(double theta, double phi) const {
    for (const Entry& entry : entries_)
      if (theta >= entry.theta && phi >= entry.phi) return false;
    return true;
  }
  /// Adds the entry (theta, phi), dropping the entries it dominates.
  void add(double theta, double phi) {
    std::vector<Entry> kept;
    for (const Entry& entry : entries_)
      if (entry.theta < theta || entry.phi < phi) kept.push_back(entry);
    kept.push_back({theta, phi});
    entries_ = std::move(kept);
  }

 private:
  struct Entry {
    double theta, phi;
  };
  std::vector<Entry> entries_;
};

}  // namespace torq::detail
