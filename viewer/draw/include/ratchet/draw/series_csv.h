// The plots' history of a run on disk: a checkpoint holds the cycle records
// but not the time series, which `ratchet run` writes to series.csv beside it.
#pragma once

#include <string>
#include <vector>

#include "ratchet/records.h"

namespace ratchet::draw {

// The rows of a series.csv (columns found by their header names) up to time
// t_max (rows after it belong to a later state than the checkpoint's).
// Empty when the file is missing or unreadable.
std::vector<SeriesSample> read_series_csv(const std::string& path, double t_max);

}  // namespace ratchet::draw
