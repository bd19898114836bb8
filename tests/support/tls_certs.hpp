#pragma once
// TLS certificates for tests of the live server's wss:// and mutual TLS, made by the
// openssl command line (EC P-256, valid one day): a CA, and leaves it signs. Files
// are <dir>/<name>.pem and <dir>/<name>.key.
#include <string>

namespace rover::testing {

/// A self-signed CA named CN=<name>; false when openssl fails.
[[nodiscard]] bool MakeTlsCa(const std::string& dir, const std::string& name);
/// A certificate CN=<name> signed by the CA `ca` made by MakeTlsCa in the same dir.
[[nodiscard]] bool MakeTlsLeaf(const std::string& dir, const std::string& name, const std::string& ca);

}  // namespace rover::testing
