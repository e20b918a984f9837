#pragma once
// `--json` output: one protobuf message as one line of JSON (proto field names, defaults
// printed), so scripts read exactly what the API returns.
#include <google/protobuf/message.h>

#include <string>

namespace tessera::node {

std::string toJson(const google::protobuf::Message& message);

}  // namespace tessera::node
