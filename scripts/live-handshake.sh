#!/usr/bin/env bash
# Prints the HTTP status a Foxglove WebSocket handshake to the live server on
# 127.0.0.1:PORT gets, with TOKEN when given: 101 when the client is let in, 401 when
# it is refused for its token, "none" when nothing answers. Bash's /dev/tcp only, so
# the demo and the container smoke test need no client tool.
#   bash scripts/live-handshake.sh PORT [TOKEN]
set -uo pipefail
port=${1:?usage: live-handshake.sh PORT [TOKEN]}
token=${2:-}
{ exec 3<>"/dev/tcp/127.0.0.1/$port"; } 2>/dev/null || { echo none; exit 0; }
printf 'GET /%s HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: cm92ZXJsaW5rLWxpdmUtMQ==\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n' \
  "${token:+?token=$token}" >&3
read -r -t 5 _ status _ <&3 || status=none
exec 3<&- 3>&-
echo "$status"
