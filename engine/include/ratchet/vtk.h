// VTK XML PolyData (.vtp, ASCII) files of a Snapshot, for ParaView and for
// tests that read them back with VTK itself. Both writers go through a
// temporary file (path + ".tmp") renamed into place, so a reader never sees a
// half-written file; they throw std::runtime_error (path and reason) on I/O
// failure and std::invalid_argument if the snapshot's arrays disagree in size.
#pragma once

#include <string>

#include "ratchet/snapshot.h"

namespace ratchet {

// One vertex per disk at (x, y, 0). Point data: radius, velocity (vx, vy, 0),
// omega, phi, coordination (z), displacement (dx, dy, 0; zeros when the
// snapshot carries no displacement field).
void write_vtk_disks(const Snapshot& snapshot, const std::string& path);

// One line per disk-disk contact (j >= 0) between the two disk centres; the
// points are all disk centres, in disk order. Cell data: fn, ft, sliding (0/1),
// force = fn n + ft t with t = (-n_y, n_x): the total contact force on disk i.
void write_vtk_contacts(const Snapshot& snapshot, const std::string& path);

}  // namespace ratchet
