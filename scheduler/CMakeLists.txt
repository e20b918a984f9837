# scheduler: jobs, task graph, leases, persistence, assembly. Knows nothing of gRPC.
find_package(OpenSSL REQUIRED)  # SHA-256 of spooled tiles, checked before a tile is acknowledged
tessera_library(tessera_scheduler . DEPS tessera_proto tessera_image_io SQLite::SQLite3 spdlog::spdlog
                fmt::fmt OpenSSL::Crypto)
