// What a run measures: a time sample, a finished loading cycle, and the
// run's closing verdict. Strains and stresses are compression-positive
// (eps_i = (L_i0 - L_i) / L_i0; gamma = eps2 - eps1 grows under the vertical
// load, as the paper plots it). Stresses in N/m, q and Delta sigma in units of P0.
#pragma once

#include <limits>
#include <string>

namespace ratchet {

struct SeriesSample {
  double t = 0.0;                 // s since the start of cyclic loading
  double sigma1 = 0.0, sigma2 = 0.0;  // applied stresses
  double sigma1_wall = 0.0, sigma2_wall = 0.0;  // measured: force of the disks on the wall / wall length
  double eps1 = 0.0, eps2 = 0.0, gamma = 0.0;
  double q = 0.0;                 // (sigma2 - sigma1) / P0, applied
  double sliding = 0.0;           // fraction of disk-disk contacts with |f_t| = mu f_n
  double kinetic = 0.0;           // J
};

struct CycleRecord {
  int cycle = 0;                  // 1-based index of the finished cycle
  double t = 0.0;                 // s, at its end
  double gamma_p = 0.0;           // permanent deviatoric strain at the cycle's end
  double rate = 0.0;              // gamma_p(N) - gamma_p(N-1)
  double eps1 = 0.0, eps2 = 0.0;  // at the cycle's end
  double eps1_r = 0.0, eps2_r = 0.0, gamma_r = 0.0;  // resilient strains: peak minus end
  double m_r = 0.0;               // resilient modulus Delta sigma / gamma_R (units of P0)
  double zeta = 0.0;              // -eps1_R / eps2_R
  double a_h = 0.0;               // loop area: closed integral of q dgamma (q from the wall forces)
  double b_l = 0.0, b_u = 0.0;    // loading / unloading branch curvature fits (docs/model.md §8.4)
  double sliding_mean = 0.0, sliding_peak = 0.0;
  double phi = 0.0;               // solid fraction at the end
  double z = 0.0;                 // mean disk-disk contacts per disk at the end
  // Energy ledger over the cycle, J (zero when off):
  double work = 0.0;              // by the applied wall loads
  double d_kinetic = 0.0, d_elastic = 0.0;
  double friction = 0.0, viscous = 0.0;
  double imbalance = 0.0;         // work - d_kinetic - d_elastic - friction - viscous
  // Rattlers of the cycle (ratchet/rattlers.h): disks that were one at any of
  // its analysis samples; and, at its end, the packing without them.
  double rattlers = 0.0;          // how many (a count, kept as a double for the raw record layout)
  double z_nr = 0.0;              // contacts per disk among the non-rattlers, at the end
  double overlap_mean = 0.0;      // mean disk-disk overlap / mean radius over touching contacts, at the end
  // Ratchet contacts (ratchet/ratchet_contacts.h, docs/model.md §8.10): how
  // many slid the same way for analysis.ratchet_cycles cycles in a row up to
  // this one, their share of the contacts' friction work (sample estimates),
  // their mean age in cycles; and, with output.fields, the fraction of them,
  // and of every touching disk-disk contact, inside a vortex cell or at its
  // rim at the cycle's end (NaN without fields or without ratchet contacts).
  double ratchet_contacts = 0.0;  // a count, kept as a double for the raw record layout
  double ratchet_dissipation = 0.0;
  double ratchet_age = 0.0;
  double ratchet_in_cells = std::numeric_limits<double>::quiet_NaN();
  double contacts_in_cells = std::numeric_limits<double>::quiet_NaN();
  // The contact network's anisotropy (ratchet/fabric.h, docs/model.md#fabric)
  // over the contacts between non-rattlers: at the peak of the cycle's load
  // (mid-cycle) and at its end (NaN in records of runs that predate them).
  double a_c_peak = std::numeric_limits<double>::quiet_NaN();
  double a_n_peak = std::numeric_limits<double>::quiet_NaN();
  double a_c_end = std::numeric_limits<double>::quiet_NaN();
  double a_n_end = std::numeric_limits<double>::quiet_NaN();
};

// The packing at one instant (prepare's report, the viewer's status): solid
// fraction, coordination with and without the rattlers of that instant.
struct PackingState {
  double phi = 0.0;               // disk area / box area (the overlaps counted twice)
  double phi_net = 0.0;           // the same with every disk-disk lens counted once: the area the disks cover
  double z = 0.0;                 // 2 x touching disk-disk contacts / disks
  double z_nr = 0.0;              // the same among the non-rattlers (isostatic: 3 with friction, 4 without)
  double rattler_fraction = 0.0;  // rattlers / disks
  double overlap_mean = 0.0;      // mean overlap of the touching disk-disk contacts / mean radius
  int rattlers = 0;
};

// The regime of the run so far, with the rule in docs/model.md.
struct Regime {
  std::string name = "undetermined";  // shakedown | ratcheting | relaxing | collapse | undetermined
  double rate = 0.0;              // fitted d gamma_P / dN over the window (analysis.window)
  double rate_error = 0.0;        // its standard error
  double gamma_r = 0.0;           // mean resilient strain over the same cycles
  std::string reason;
  // The cycles of the fit (analysis.window, ratchet/steady_window.h), inclusive.
  int window_first = 0, window_last = 0;
  bool window_steady = false;     // found from the data and levelled off (false for second_half)
  std::string window_note;
};

}  // namespace ratchet
