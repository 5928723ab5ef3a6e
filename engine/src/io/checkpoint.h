// The checkpoint format (Simulation::save_checkpoint, load_checkpoint): the
// magic, a format number, the version that wrote it, the scene as JSON, the
// World's and the protocol's whole state in native byte order, metadata,
// an FNV-1a checksum of everything before it.
#pragma once

#include <cstdint>

namespace ratchet {

constexpr char kMagic[8] = {'R', 'A', 'T', 'C', 'H', 'C', 'K', 'P'};
// 5: the cycle records' fabric columns, and the fabric at the cycle's peak so far.
// 4 (still read): the ratchet-contact tracker, and the cycle records' ratchet columns.
// 3 (still read): the rattlers of the cycle so far and of the last one, and the cycle
// records' rattler columns. 2 (still read): the disks in the engine's
// internal order, followed by their input ids (integration.disk_order).
// 1 (still read): no ids, the disks in input order.
constexpr std::uint32_t kCheckpointFormat = 5;
constexpr std::uint32_t kOldestCheckpointFormat = 1;

}  // namespace ratchet
