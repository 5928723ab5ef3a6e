// VTK XML PolyData (.vtp) files of a Snapshot, for ParaView and for tests
// that read them back with VTK itself, and the .pvd collection that gives
// ParaView each file's time. Every file carries FieldData TimeValue (the
// snapshot's time, s) and cycle. The writers go through a
// temporary file (path + ".tmp") renamed into place, so a reader never sees a
// half-written file; they throw std::runtime_error (path and reason) on I/O
// failure and std::invalid_argument if the snapshot's arrays disagree in size.
#pragma once

#include <string>
#include <vector>

#include "ratchet/snapshot.h"

namespace ratchet {

// binary: the arrays as raw appended data (compact, exact, fast to read);
// ascii: every value as text (shortest form that reads back exactly).
enum class VtkEncoding { binary, ascii };

// One vertex per disk at (x, y, 0). Point data: id (the disk's index in the
// input order), radius, velocity (vx, vy, 0), omega, phi, coordination (z),
// displacement (dx, dy, 0; zeros when the snapshot carries no displacement field).
void write_vtk_disks(const Snapshot& snapshot, const std::string& path,
                     VtkEncoding encoding = VtkEncoding::binary);

// One line per disk-disk contact (j >= 0) between the two disk centres; the
// points are all disk centres, in disk order. Cell data: fn, ft, sliding (0/1),
// force = fn n + ft t with t = (-n_y, n_x): the total contact force on disk i.
// Point data: id.
void write_vtk_contacts(const Snapshot& snapshot, const std::string& path,
                        VtkEncoding encoding = VtkEncoding::binary);

// The four walls as lines along the box [0, L1] x [0, L2]. Cell data: wall
// (-1 left, -2 bottom, -3 right, -4 top, as in SnapshotContact::j), sigma
// (applied) and sigma_wall (measured), N/m.
void write_vtk_walls(const Snapshot& snapshot, const std::string& path,
                     VtkEncoding encoding = VtkEncoding::binary);

// Adds `files` (names relative to the .pvd, one part each, in this order) at
// `cycle` and `time` (s) to the collection at pvd_path, dropping any entry of
// this cycle or later, and rewrites it atomically. Returns every file listed.
std::vector<std::string> update_vtk_collection(const std::string& pvd_path, int cycle, double time,
                                               const std::vector<std::string>& files);
// The files a collection written by update_vtk_collection lists (none if it does not exist).
std::vector<std::string> vtk_collection_files(const std::string& pvd_path);

}  // namespace ratchet
