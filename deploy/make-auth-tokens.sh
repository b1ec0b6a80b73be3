#!/bin/sh
# Prints a new tokens file for `uavrecon-server --auth-tokens`: one `read` and one `full`
# token of 32 random bytes each (base64url, 43 characters), from /dev/urandom.
#   deploy/make-auth-tokens.sh > tokens.txt && chmod 600 tokens.txt
# Give the full token to who may change things (UAVRECON_TOKEN for the CLI, the viewer's
# sign-in field), the read token to dashboards. docs/service.md, section Security.
set -eu
token() { head -c 32 /dev/urandom | base64 | tr '+/' '-_' | tr -d '=\n'; }
echo "# uavrecon-server --auth-tokens file, made $(date -u +%Y-%m-%dT%H:%MZ): TOKEN ROLE"
echo "$(token) read"
echo "$(token) full"
