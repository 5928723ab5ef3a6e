// Rattlers: disks that carry no load, so their motion over a cycle is the
// rattling of a loose disk in its cage, not the deformation of the packing
// (docs/model.md#rattlers). Every kinematic analysis (the affine fit, the
// coarse-grained field and its vortex cells, the persistence correlations)
// leaves them out; the solid fraction and the coordination are reported with
// and without them.
//
// Definition: at one instant a disk is a rattler when it is removed by the
// repeated deletion of disks with fewer than `min_contacts` load-bearing
// contacts (touching, normal force > 0; a wall contact counts). Repeated,
// because removing a rattler can leave a neighbour with too few contacts:
// what remains is the load-bearing backbone, the standard reading of jammed
// packings. min_contacts = 2: a frictional disk can hold two contacts in
// equilibrium (two forces along the chord through both contact points, each
// within its friction cone); one contact can carry no force at all. A
// frictionless disk needs 3 (d + 1 in 2D); the threshold is a scene key.
// A disk is a rattler of a cycle when it is one at any of the cycle's
// analysis samples (analysis.samples_per_cycle, its start and its end).
#pragma once

#include <cstdint>
#include <vector>

namespace ratchet {

// n disks; contacts as pairs (ci[k], cj[k]) of disk indices, load-bearing
// only; wall[k]: load-bearing wall contacts of disk k (may be empty: none).
// Returns 1 for a rattler, 0 for a disk of the backbone.
std::vector<std::uint8_t> find_rattlers(int n, const std::vector<int>& ci, const std::vector<int>& cj,
                                        const std::vector<int>& wall, int min_contacts = 2);

}  // namespace ratchet
