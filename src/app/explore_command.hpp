#pragma once
// booming explore: the interactive explorer (ui/explore/), its options as the command line fills them.
#include "ui/explore/explore.hpp"

namespace booming::app {

using ExploreOptions = ui::explore::Options;
using ExploreError = ui::explore::ExploreError;

inline int exploreCommand(const ExploreOptions& options) { return ui::explore::explore(options); }

}  // namespace booming::app
