#!/bin/sh
# roverlink container entrypoint: runs the named process with the rest of the
# arguments, as PID 1 (exec), so SIGTERM from `docker stop` reaches it directly and
# it shuts down cleanly (the recorder finalises its MCAP file).
#
#   vehicle  ARGS...   rover-vehicle ARGS
#   operator ARGS...   rover-operator ARGS
#   bridge   ARGS...   rover-bridge ARGS   (record / play / info / recover)
#   rover-* ARGS...    that executable;  anything else is run as given (e.g. sh)
set -eu
usage() {
  echo "usage: <image> vehicle|sim|operator|bridge [ARGS...]   (installed: $(cd /usr/local/bin && ls rover-* 2>/dev/null | tr '\n' ' '))"
}
if [ "$#" -eq 0 ] || [ "$1" = "--help" ] || [ "$1" = "-h" ]; then
  usage
  exit 0
fi
name=$1
shift
case "$name" in
  vehicle|sim|operator|bridge) exe=/usr/local/bin/rover-$name ;;
  rover-*) exe=/usr/local/bin/$name ;;
  *) exec "$name" "$@" ;;
esac
if [ ! -x "$exe" ]; then
  echo "roverlink-entrypoint: $exe is not in this image" >&2
  usage >&2
  exit 127
fi
exec "$exe" "$@"
