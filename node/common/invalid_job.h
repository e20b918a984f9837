#pragma once
// A job spec the master refuses; `field` is the path of the offending field in JobSpec.
#include <stdexcept>
#include <string>

namespace tessera::node {

struct InvalidJob : std::runtime_error {
  InvalidJob(std::string field, const std::string& problem)
      : std::runtime_error(field + ": " + problem), field(std::move(field)) {}
  std::string field;
};

}  // namespace tessera::node
