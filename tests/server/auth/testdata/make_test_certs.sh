#!/bin/sh
# Regenerates the TLS files of the auth and TLS tests: a self-signed certificate for
# localhost / 127.0.0.1 valid for 100 years, its key, and an unrelated key (for the
# mismatch test). Test material only: never use these keys for a real server.
set -e
cd "$(dirname "$0")"
openssl req -x509 -newkey rsa:2048 -nodes -keyout server_key.pem -out server_cert.pem -days 36500 \
  -subj "/CN=localhost" -addext "subjectAltName=DNS:localhost,IP:127.0.0.1"
openssl genpkey -algorithm RSA -pkeyopt rsa_keygen_bits:2048 -out other_key.pem
