# Sourced by the scripts that run DDS: a network namespace with only a
# loopback interface (multicast on, so RustDDS discovers any number of
# participants), so that no DDS packet can reach another host whatever the
# participants are configured to do.

# netns_up NAME — create (or re-create) the namespace. Fails when this
# machine forbids namespaces (not root, or no CAP_SYS_ADMIN).
netns_up() {
  local ns=$1
  ip netns del "$ns" 2>/dev/null || true
  ip netns add "$ns" || return 1
  ip netns exec "$ns" ip link set lo up || return 1
  ip netns exec "$ns" ip link set lo multicast on || return 1
}

netns_down() {
  local ns=$1
  # Processes still inside keep the namespace alive; end them first.
  local pids
  pids=$(ip netns pids "$ns" 2>/dev/null || true)
  [ -n "$pids" ] && kill -TERM $pids 2>/dev/null && sleep 1 && kill -KILL $pids 2>/dev/null
  ip netns del "$ns" 2>/dev/null || true
}

# The interfaces of the namespace other than lo (must be none).
netns_foreign_links() {
  ip netns exec "$1" ip -o link show | awk -F': ' '{print $2}' | grep -v '^lo$' || true
}
