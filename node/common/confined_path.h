#pragma once
// Paths a client gives (outputs, asset roots, scene assets) must stay inside a root directory
// of the master: absolute paths and `..` components are refused before anything touches disk.
#include <filesystem>
#include <string>

namespace tessera::node {

// `relative` joined to `root`, lexically normalised. Throws InvalidJob naming `field` when
// `relative` is absolute, has a `..` component, or is empty while `allowEmpty` is false.
std::filesystem::path confinedPath(const std::filesystem::path& root, const std::string& relative,
                                   const std::string& field, bool allowEmpty = false);

}  // namespace tessera::node
