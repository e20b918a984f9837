#include "node/common/credentials.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace tessera::node {
namespace {

std::string readPem(const std::filesystem::path& file, const char* what) {
  std::ifstream stream(file);
  if (!stream) throw std::runtime_error(std::string("cannot read ") + what + " " + file.string());
  std::string text(std::istreambuf_iterator<char>(stream), {});
  if (text.find("-----BEGIN") == std::string::npos)
    throw std::runtime_error(std::string(what) + " " + file.string() + " is not a PEM file");
  return text;
}

}  // namespace

std::shared_ptr<grpc::ServerCredentials> serverCredentials(const TlsFiles* tls) {
  if (!tls) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back(
      {readPem(tls->privateKey, "TLS key"), readPem(tls->certificate, "TLS certificate")});
  return grpc::SslServerCredentials(options);
}

std::shared_ptr<grpc::ChannelCredentials> channelCredentials(
    const std::filesystem::path& rootCertificate) {
  if (rootCertificate.empty()) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = readPem(rootCertificate, "TLS root certificate");
  return grpc::SslCredentials(options);
}

}  // namespace tessera::node
