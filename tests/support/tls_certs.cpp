#include "tls_certs.hpp"

#include "command.hpp"

namespace rover::testing {
namespace {

bool OpenSsl(const std::string& args) {
  return RunCommand("openssl " + args + " >/dev/null 2>&1").exit_code == 0;
}

std::string File(const std::string& dir, const std::string& name, const char* ext) {
  return "'" + dir + "/" + name + ext + "'";
}

}  // namespace

bool MakeTlsCa(const std::string& dir, const std::string& name) {
  return OpenSsl("req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 1 -subj /CN=" + name +
                 " -keyout " + File(dir, name, ".key") + " -out " + File(dir, name, ".pem"));
}

bool MakeTlsLeaf(const std::string& dir, const std::string& name, const std::string& ca) {
  return OpenSsl("req -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -subj /CN=" + name + " -keyout " +
                 File(dir, name, ".key") + " -out " + File(dir, name, ".csr")) &&
         OpenSsl("x509 -req -days 1 -in " + File(dir, name, ".csr") + " -CA " + File(dir, ca, ".pem") +
                 " -CAkey " + File(dir, ca, ".key") + " -CAcreateserial -out " + File(dir, name, ".pem"));
}

}  // namespace rover::testing
