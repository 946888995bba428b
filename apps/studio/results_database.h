// The results browser reads a database through store::ResultsReader (its queries, its file
// checks and messages); these are its names in the studio.
#ifndef GESIM_APPS_STUDIO_RESULTS_DATABASE_H_
#define GESIM_APPS_STUDIO_RESULTS_DATABASE_H_

#include "gesim/store/results_reader.h"

namespace gesim::studio {

using ResultsDatabase = store::ResultsReader;
using store::ConfigurationRow;
using store::GroupTimingRow;
using store::ResultsFilter;
using store::RunRow;
using store::TrainingSampleRow;

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_RESULTS_DATABASE_H_
