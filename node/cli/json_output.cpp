#include "node/cli/json_output.h"

#include <google/protobuf/util/json_util.h>

#include <stdexcept>

namespace tessera::node {

std::string toJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) throw std::runtime_error("cannot print JSON: " + status.ToString());
  return json;
}

}  // namespace tessera::node
