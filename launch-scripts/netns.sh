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

# A vessel and a shore network: two namespaces (each with lo up, multicast
# on) joined by a veth pair, nothing else. The veth ends are created directly
# inside the namespaces under fixed names — `veth-vessel` (10.213.0.1/24) in
# VESSEL, `veth-shore` (10.213.0.2/24) in SHORE — so pairs of different runs
# never collide as long as the namespace names differ (make them unique, e.g.
# with the pid). Nothing is attached to an interface of the calling
# namespace: no packet of the pair can leave the machine. Made from inside
# `ip netns exec` (as test-all.sh runs the tests), which gives its command a
# mount namespace of its own, the names work only for the process that made
# them and its children: elsewhere `ip netns list` shows them, but
# `ip netns exec`/`pids` cannot use them.
NETNS_VETH_VESSEL=veth-vessel
NETNS_VETH_SHORE=veth-shore
NETNS_ADDR_VESSEL=10.213.0.1
NETNS_ADDR_SHORE=10.213.0.2

# netns_pair_up VESSEL SHORE — create (or re-create) both namespaces and the
# link, up. Fails (leaving nothing behind) when namespaces cannot be made.
netns_pair_up() {
  local v=$1 s=$2
  netns_pair_down "$v" "$s"
  if netns_up "$v" && netns_up "$s" \
    && ip link add "$NETNS_VETH_VESSEL" netns "$v" type veth peer name "$NETNS_VETH_SHORE" netns "$s" \
    && ip -n "$v" addr add "$NETNS_ADDR_VESSEL/24" dev "$NETNS_VETH_VESSEL" \
    && ip -n "$s" addr add "$NETNS_ADDR_SHORE/24" dev "$NETNS_VETH_SHORE" \
    && netns_link "$v" "$s" up; then
    return 0
  fi
  netns_pair_down "$v" "$s"
  return 1
}

# netns_pair_down VESSEL SHORE — end the processes inside, remove both
# namespaces (deleting a namespace deletes its veth end, and with it the peer).
netns_pair_down() {
  netns_down "$1"
  netns_down "$2"
}

# netns_link VESSEL SHORE up|down — restore or cut the link: both veth ends
# set administratively up or down, as a radio link that is lost. Down takes
# the subnet route away in both namespaces (sending to the peer, or multicast
# on the veth, then fails with "Network is unreachable"); each end's own
# address stays reachable inside its namespace. Up brings the route back.
# (RustDDS needs no multicast route: it names the interface of every
# multicast it sends.)
netns_link() {
  local v=$1 s=$2 state=$3
  case "$state" in
    up)
      ip -n "$v" link set "$NETNS_VETH_VESSEL" up multicast on || return 1
      ip -n "$s" link set "$NETNS_VETH_SHORE" up multicast on || return 1
      ;;
    down)
      ip -n "$v" link set "$NETNS_VETH_VESSEL" down || return 1
      ip -n "$s" link set "$NETNS_VETH_SHORE" down || return 1
      ;;
    *)
      echo "netns_link VESSEL SHORE up|down" >&2
      return 2
      ;;
  esac
}
