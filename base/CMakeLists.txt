# cagebench::base: errors, files that appear whole, JSON files.
cagebench_library(base PUBLIC_DEPS nlohmann_json::nlohmann_json)
