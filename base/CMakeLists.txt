# cagebench::base: errors, files that appear whole, JSON files, the content store.
find_package(OpenSSL REQUIRED)
cagebench_library(base PUBLIC_DEPS nlohmann_json::nlohmann_json PRIVATE_DEPS OpenSSL::Crypto)
