# Sourced by the scripts that build the stack: the system packages the build
# needs besides Rust. ros2-client's `security` feature (DDS Security, always
# built) links the system OpenSSL through pkg-config.

# ensure_build_deps — installs libssl-dev and pkg-config with apt when they
# are missing (as root, e.g. on CI's clean Debian machine); otherwise says
# what to install and fails.
ensure_build_deps() {
  if command -v pkg-config >/dev/null && pkg-config --exists openssl; then
    return 0
  fi
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "== setup: installing libssl-dev pkg-config (OpenSSL for DDS Security)" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libssl-dev pkg-config >/dev/null
    return $?
  fi
  echo "the build needs OpenSSL's headers and pkg-config (Debian: apt-get install libssl-dev pkg-config)" >&2
  return 1
}
