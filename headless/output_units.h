// The unit of every column of the run's tables and of the VTK arrays, as
// summary.json's "units" (docs/outputs.md). "1": a pure number; "P0": in units
// of the confining stress P0 (summary.json: scene.loading.p0 times k_n, N/m);
// "R_mean": in mean disk radii.
// tests/tools/vtk_readback.py checks that the CSV headers have exactly these columns.
#pragma once

#include <nlohmann/json.hpp>

namespace ratchet {

inline nlohmann::ordered_json output_units() {
  return {
      {"series.csv",
       {{"t", "s"}, {"sigma1", "N/m"}, {"sigma2", "N/m"}, {"sigma1_wall", "N/m"}, {"sigma2_wall", "N/m"},
        {"eps1", "1"}, {"eps2", "1"}, {"gamma", "1"}, {"q", "P0"}, {"sliding", "1"}, {"kinetic", "J"}}},
      {"cycles.csv",
       {{"cycle", "1"}, {"t", "s"}, {"gamma_p", "1"}, {"rate", "1/cycle"}, {"eps1", "1"}, {"eps2", "1"},
        {"eps1_r", "1"}, {"eps2_r", "1"}, {"gamma_r", "1"}, {"m_r", "P0"}, {"zeta", "1"}, {"a_h", "P0"},
        {"b_l", "1/P0^2"}, {"b_u", "1/P0^2"}, {"sliding_mean", "1"}, {"sliding_peak", "1"}, {"phi", "1"},
        {"z", "1"}, {"work", "J"}, {"d_kinetic", "J"}, {"d_elastic", "J"}, {"friction", "J"}, {"viscous", "J"},
        {"imbalance", "J"}, {"rattlers", "1"}, {"z_nr", "1"}, {"overlap_mean", "R_mean"},
        {"ratchet_contacts", "1"}, {"ratchet_dissipation", "1"}, {"ratchet_age", "cycle"},
        {"ratchet_in_cells", "1"}, {"contacts_in_cells", "1"}, {"a_c_peak", "1"}, {"a_n_peak", "1"},
        {"a_c_end", "1"}, {"a_n_end", "1"}}},
      {"persistence.csv",
       {{"cycle", "1"}, {"lag", "cycle"}, {"disks", "1"}, {"c_nonaffine", "1"}, {"c_nonaffine_all", "1"},
        {"vorticity_disks", "1"}, {"c_vorticity", "1"}}},
      {"vtk",
       {{"TimeValue", "s"}, {"cycle", "1"}, {"Points", "m"}, {"id", "1"}, {"radius", "m"}, {"velocity", "m/s"},
        {"omega", "rad/s"}, {"phi", "rad"}, {"coordination", "1"}, {"displacement", "m"}, {"fn", "N"},
        {"ft", "N"}, {"force", "N"}, {"sliding", "1"}, {"wall", "1"}, {"sigma", "N/m"}, {"sigma_wall", "N/m"}}},
  };
}

}  // namespace ratchet
