#pragma once
// The short-range neighbour structure of the steps between refreshes of the crowd velocity
// (docs/model.md "Two clocks"): for each particle, the particles within d + skin of it at
// the last binning, in one list per particle (each pair in both lists). Those steps read
// ~5 partners per agent instead of the ~80 candidates of the h-cutoff windows.
//
// A pair within d now was within d + skin at the last binning (each moved less than skin/2
// since), so the list holds every contact until the bins are rebuilt; it is rebuilt with
// them. It is built from the binning positions and the slot order alone, so a resumed run
// builds the same list, and each particle's contact forces are summed in list order: the
// results do not depend on the thread count.

#include <cstdint>
#include <vector>

#include "crowd_kernel.hpp"
#include "worker_team.hpp"

namespace sweep::engine {

class ContactList {
 public:
  /// Partners of every slot from the grid's candidate windows (which hold every pair within
  /// h + skin >= d + skin in binned distance), by binned distance < reach.
  /// Each of the team's threads fills the lists of a contiguous run of slots, from its own
  /// slots' windows and those of the two cell rows below that reach into the run; the list
  /// is the same for any number of threads.
  void build(const CrowdParticles& particles, const CellGrid& grid, double reach, WorkerTeam& team);

  /// Work of slots [0, s) in accelerations() and the kick and drift after it, to share
  /// slots among threads: their partners (walls' too, which accelerations() skips; the
  /// measured speeds correct for it) and a fixed cost per slot.
  double work_before(std::size_t s) const { return kPerSlot * static_cast<double>(s) + start_[s]; }
  /// The first slot s with work_before(s) >= share * work_before(size).
  std::size_t slot_at_share(double share) const;
  /// Partners of slot s, ascending: [partners_begin(s), partners_end(s)).
  const std::uint32_t* partners_begin(std::size_t s) const { return partner_.data() + start_[s]; }
  const std::uint32_t* partners_end(std::size_t s) const { return partner_.data() + start_[s + 1]; }
  /// The partners of slot s above it (those below come first): [partners_above(s),
  /// partners_end(s)). Each pair is one slot's partner above it in one list alone.
  const std::uint32_t* partners_above(std::size_t s) const { return partner_.data() + above_[s]; }
  /// The lowest partner of any slot from s on (n if none): slots from the first s with
  /// lowest_partner_from(s) >= b have no partner below b.
  std::uint32_t lowest_partner_from(std::size_t s) const { return lowest_from_[s]; }

 private:
  static constexpr double kPerSlot = 3;  ///< a slot's kick, drift, force law: ~3 contacts
  std::vector<std::uint32_t> start_;     ///< partners of slot s: partner_[start_[s], start_[s+1])
  std::vector<std::uint32_t> partner_;   ///< slots, ascending within each list
  std::vector<std::uint32_t> above_;     ///< index in partner_ of slot s's first partner > s
  std::vector<std::uint32_t> lowest_from_;  ///< the lowest partner of the slots from s on
  /// Pairs (s, j), s < j, found by each thread in the last build, in ascending s: those
  /// with s or j in its run (a pair across two runs is in both threads' vectors).
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found_;
};

}  // namespace sweep::engine
