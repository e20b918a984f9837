# scheduler: jobs, task graph, leases, persistence, assembly. Knows nothing of gRPC.
tessera_library(tessera_scheduler . DEPS tessera_proto tessera_image_io SQLite::SQLite3 spdlog::spdlog
                fmt::fmt)
