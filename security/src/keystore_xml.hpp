#pragma once
// Reading the keystore's security documents (internal): the grant of one subject in a
// permissions document. Writing them is public (GovernanceXml, PermissionsXml).
#include <cstdint>
#include <string>

namespace rover::security {

/// Why the grant for `subject` (RFC 2253 text) in the permissions XML cannot be used
/// at `now_unix_s`: no such grant, unreadable or out-of-window validity dates; ""
/// when it can.
[[nodiscard]] std::string GrantProblem(const std::string& permissions_xml, const std::string& subject,
                                       int64_t now_unix_s);

}  // namespace rover::security
