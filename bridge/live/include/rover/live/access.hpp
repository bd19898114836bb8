#pragma once
// Who may open the live server (docs/LIVE.md "Access"): checked on the HTTP upgrade
// request, before any WebSocket frame, so a refused client never sees a channel.
//   - a token: the server's per-start secret, given as the URL's `token` query
//     parameter (ws://127.0.0.1:8765/?token=...) or as `Authorization: Bearer ...`;
//   - an Origin allow-list: a browser always sends the page's origin, so a web page on
//     another site cannot reach the server through a local browser (cross-site
//     WebSocket). Loopback pages (http://localhost:8080, a local viewer) are allowed,
//     clients that send no Origin (not a browser) too; others only if listed.
// Pure: no sockets, no DDS (NewAccessToken reads the OS's random source).
#include <string>
#include <string_view>
#include <vector>

namespace rover::live {

struct AccessPolicy {
  std::string token;                         ///< "" = no token asked
  std::vector<std::string> allowed_origins;  ///< exact "scheme://host[:port]", or "*" for any
};

/// What the upgrade request says about its client.
struct HandshakeRequest {
  std::string resource;       ///< the request target: "/?token=..."
  std::string origin;         ///< the Origin header ("" = none)
  std::string authorization;  ///< the Authorization header ("" = none)
};

struct AccessDecision {
  int http_status = 0;  ///< 0 = allowed; 401 no or wrong token, 403 origin not allowed
  std::string reason;   ///< for the log: "no token", "wrong token", "origin https://x not allowed"

  [[nodiscard]] bool allowed() const { return http_status == 0; }
};

[[nodiscard]] AccessDecision CheckHandshake(const AccessPolicy& policy, const HandshakeRequest& request);

/// http(s)://localhost, 127.x.x.x or [::1], any port.
[[nodiscard]] bool IsLoopbackOrigin(std::string_view origin);

/// The value of query parameter `name` in a request target ("" when absent), %-decoded.
[[nodiscard]] std::string QueryParameter(std::string_view resource, std::string_view name);

/// 32 random bytes as 64 hex digits, from OpenSSL's generator; "" if it fails.
[[nodiscard]] std::string NewAccessToken();

}  // namespace rover::live
