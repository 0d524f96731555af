#pragma once
#include <nlohmann/json.hpp>

namespace lwir {

// Versions of every library the project links, as a JSON object (recorded in provenance and
// printed by --version).
nlohmann::json library_versions();

}  // namespace lwir
