#pragma once
// Transport security: plaintext by default (loopback, trusted networks), TLS from PEM files when
// asked. Tests make a self-signed certificate with the openssl command.
#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <memory>

namespace tessera::node {

struct TlsFiles {
  std::filesystem::path certificate;  // PEM certificate chain of the server
  std::filesystem::path privateKey;   // PEM private key of the server
};

// Throws std::runtime_error naming the file when one cannot be read.
std::shared_ptr<grpc::ServerCredentials> serverCredentials(const TlsFiles* tls);

// `rootCertificate` empty means plaintext; otherwise TLS trusting that PEM (self-signed ok).
std::shared_ptr<grpc::ChannelCredentials> channelCredentials(
    const std::filesystem::path& rootCertificate);

}  // namespace tessera::node
