#!/usr/bin/env bash
# Creates (or adds enclaves to) a DDS Security 1.1 keystore for a vessel and
# its shore posts, in the layout SROS2 uses (`ros2 security create_keystore`
# / `create_enclave`), with openssl only:
#
#   KEYSTORE/public/{ca,identity_ca,permissions_ca}.cert.pem
#   KEYSTORE/private/{ca,identity_ca,permissions_ca}.key.pem
#   KEYSTORE/enclaves/governance.{xml,p7s}
#   KEYSTORE/enclaves/<enclave>/{cert.pem,key.pem,identity_ca.cert.pem,
#       permissions_ca.cert.pem,governance.p7s,permissions.xml,permissions.p7s}
#
#   make-keystore.sh KEYSTORE [--vessel /usv ...] [--post ID ...] [--observer NAME ...]
#                    [--domain N] [--days N] [--ca-from OTHER_KEYSTORE] [--new-ca] [--reissue]
#                    [--shore-only]
#
# Enclaves: one per vessel node (/usv/sensor_bridge, ..., /usv/vessel_link)
# and test equipment (/usv/vessel_sim, /usv/bag_recorder, /usv/bag_player)
# for every --vessel (default /usv); /shore/<ID> for every --post (may
# command: publishes <vessel>/shore/*); /shore/<NAME> for every --observer
# (a valid identity that may only watch). Permissions (DDS topic names, as
# ROS 2 mangles them: rt/usv/shore/command):
#   vessel nodes   publish rt/<ns>/* except rt/<ns>/shore/* (and, but for
#                  vessel_link, except the orders control/command,
#                  alarms/ack, plan/route); subscribe everything of the vessel
#   shore posts    publish rt/<ns>/shore/*; subscribe everything
#   observers      subscribe everything, publish nothing of the vessel
#   test equipment vessel_sim and bag_player publish what they replay
#                  (rt/clock, the vessel's topics), bag_recorder subscribes
# Every participant may also use what ros2-client itself needs
# (ros_discovery_info, rt/rosout, rt/parameter_events, rt/clock to read).
#
# One CA serves as identity and permissions CA (as SROS2 does); keys are
# ECDSA prime256v1 (SROS2's), unencrypted (RustDDS cannot read encrypted
# identity keys; protect them by file permissions). Validity starts at the
# time this script runs and lasts --days (default 3650).
#
# Run again on an existing keystore to add enclaves: its CA and the
# enclaves it has are kept (a new CA only with --new-ca, which reissues
# every enclave named; --reissue renews the named enclaves' keys,
# certificates and permissions, e.g. after a change of --domain).
# --ca-from OTHER signs the enclaves made by this run with OTHER's CA
# instead: a participant whose identity comes from a foreign CA (tests).
# --shore-only makes only the --post and --observer enclaves, none of the
# vessels' (their namespaces still bound what posts and observers may do):
# e.g. a keystore of another CA that holds just a stranger's post.
# The governance's protection kinds, and why, are stated where it is written.
set -euo pipefail

usage() { awk 'NR > 1 && /^#/ { print; next } NR > 1 { exit }' "$0"; }

keystore=""
vessels=()
posts=()
observers=()
domain=0
days=3650
ca_from=""
new_ca=0
reissue=0
shore_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --vessel) vessels+=("$2"); shift 2 ;;
    --post) posts+=("$2"); shift 2 ;;
    --observer) observers+=("$2"); shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --days) days=$2; shift 2 ;;
    --ca-from) ca_from=$2; shift 2 ;;
    --new-ca) new_ca=1; reissue=1; shift ;;
    --reissue) reissue=1; shift ;;
    --shore-only) shore_only=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "make-keystore: unknown option $1" >&2; exit 2 ;;
    *)
      [ -z "$keystore" ] || { echo "make-keystore: one KEYSTORE only ($keystore, $1)" >&2; exit 2; }
      keystore=$1; shift ;;
  esac
done
[ -n "$keystore" ] || { usage >&2; exit 2; }
[ ${#vessels[@]} -gt 0 ] || vessels=(/usv)
case "$domain" in ''|*[!0-9]*) echo "make-keystore: --domain $domain: a domain id 0..232" >&2; exit 2 ;; esac
[ "$domain" -le 232 ] || { echo "make-keystore: --domain $domain: a domain id 0..232" >&2; exit 2; }
case "$days" in ''|*[!0-9]*|0) echo "make-keystore: --days $days: a whole number of days ≥ 1" >&2; exit 2 ;; esac
for v in "${vessels[@]}"; do
  [[ "$v" =~ ^(/[A-Za-z][A-Za-z0-9_]*)+$ ]] || { echo "make-keystore: --vessel $v: a ROS namespace such as /usv" >&2; exit 2; }
done
for p in "${posts[@]}" "${observers[@]}"; do
  # The id becomes a directory and a certificate's CN: no path separators,
  # nothing a shell or XML would read differently.
  [[ "$p" =~ ^[A-Za-z0-9][A-Za-z0-9_.-]*$ ]] || { echo "make-keystore: post/observer id $p: letters, digits, _ . -" >&2; exit 2; }
done
command -v openssl >/dev/null || { echo "make-keystore: openssl not found" >&2; exit 1; }

umask 077
mkdir -p "$keystore/public" "$keystore/private" "$keystore/enclaves"
keystore=$(cd "$keystore" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

# --- the CA -----------------------------------------------------------------
ca_cert="$keystore/public/ca.cert.pem"
ca_key="$keystore/private/ca.key.pem"
if [ -f "$ca_key" ] && [ $new_ca -eq 0 ]; then
  echo "make-keystore: keeping the CA of $keystore (--new-ca to replace it)" >&2
else
  if [ -f "$ca_key" ]; then
    echo "make-keystore: --new-ca: replacing the CA of $keystore; enclaves signed by the old one stop working" >&2
  fi
  # digitalSignature besides keyCertSign: as permissions CA it signs the
  # governance and permissions documents (S/MIME), and Cyclone DDS verifies
  # them with OpenSSL's S/MIME signer check, which refuses a signer without
  # it ("unsuitable certificate purpose"; RustDDS does not check).
  openssl ecparam -name prime256v1 -out "$work/ec.pem"
  openssl req -x509 -new -newkey param:"$work/ec.pem" -nodes -keyout "$ca_key" -out "$ca_cert" \
    -days "$days" -subj "/CN=usv-nav keystore CA $(basename "$keystore")" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" 2>/dev/null
fi
for role in identity_ca permissions_ca; do
  ln -sf ca.cert.pem "$keystore/public/$role.cert.pem"
  ln -sf ca.key.pem "$keystore/private/$role.key.pem"
done

# The CA that signs this run's enclaves.
sign_cert=$ca_cert
sign_key=$ca_key
if [ -n "$ca_from" ]; then
  sign_cert="$ca_from/public/ca.cert.pem"
  sign_key="$ca_from/private/ca.key.pem"
  [ -f "$sign_cert" ] && [ -f "$sign_key" ] || { echo "make-keystore: --ca-from $ca_from: no public/ca.cert.pem and private/ca.key.pem" >&2; exit 1; }
fi

smime_sign() { # IN OUT
  openssl smime -sign -in "$1" -text -out "$2" -signer "$sign_cert" -inkey "$sign_key"
}

# --- governance ---------------------------------------------------------------
# No unauthenticated participant, join access control, read and write access
# control on every topic; discovery and liveliness encrypted; every DATA,
# DATA_FRAG, HEARTBEAT and ACKNACK submessage of every topic encrypted
# (metadata_protection_kind ENCRYPT: the payload travels inside the
# encrypted submessage). Not data_protection_kind ENCRYPT: RustDDS 0.15.1
# encrypts each fragment of a large sample on its own (rtps/message.rs
# data_frag_msg) while the reader decrypts the reassembled sample, so every
# sample larger than one fragment (the plan, the alert list,
# ros_discovery_info) is lost — the submessage encryption protects the same
# bytes. rtps_protection_kind ENCRYPT as well: RustDDS announces topics
# (DCPSTopic) without discovery protection, so without it the topic names
# (rt/usv/nav/cg) travel in plaintext; with it every RTPS message but the
# authentication handshake (which carries the identity certificates and
# permissions documents in plaintext, as DDS Security 1.1 specifies) is
# encrypted.
# The USV_KEYSTORE_*_PROTECTION variables override the kinds, to retest
# after a RustDDS upgrade.
governance_xml="$keystore/enclaves/governance.xml"
cat >"$governance_xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>$domain</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>${USV_KEYSTORE_DISCOVERY_PROTECTION:-ENCRYPT}</discovery_protection_kind>
      <liveliness_protection_kind>${USV_KEYSTORE_LIVELINESS_PROTECTION:-ENCRYPT}</liveliness_protection_kind>
      <rtps_protection_kind>${USV_KEYSTORE_RTPS_PROTECTION:-ENCRYPT}</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>${USV_KEYSTORE_METADATA_PROTECTION:-ENCRYPT}</metadata_protection_kind>
          <data_protection_kind>${USV_KEYSTORE_DATA_PROTECTION:-NONE}</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
if [ -z "$ca_from" ]; then
  smime_sign "$governance_xml" "$keystore/enclaves/governance.p7s"
fi

# --- enclaves -------------------------------------------------------------------
topics_xml() { # TOPIC...
  local t
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
}

# ros2-client's own traffic: every participant announces its nodes and logs.
ros_pub=(ros_discovery_info rt/rosout rt/parameter_events)
ros_sub=(ros_discovery_info rt/rosout rt/parameter_events rt/clock)

# make_enclave ENCLAVE then the grant's rules as XML on stdin.
make_enclave() {
  local enclave=$1 dir="$keystore/enclaves$1"
  if [ $reissue -eq 0 ] && [ -z "$ca_from" ] && [ -f "$dir/cert.pem" ] && [ -f "$dir/permissions.p7s" ]; then
    # Its identity stays; only the governance is brought up to date.
    cat >/dev/null
    cp "$keystore/enclaves/governance.p7s" "$dir/governance.p7s"
    echo "  $enclave (kept; --reissue to renew)"
    return 0
  fi
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -out "$work/ec.pem"
  openssl req -new -newkey param:"$work/ec.pem" -nodes -keyout "$dir/key.pem" -out "$work/req.pem" \
    -subj "/CN=${enclave//\//\\/}" 2>/dev/null
  openssl x509 -req -in "$work/req.pem" -CA "$sign_cert" -CAkey "$sign_key" -CAcreateserial \
    -CAserial "$work/serial" -days "$days" -out "$dir/cert.pem" 2>/dev/null
  cp "$sign_cert" "$dir/identity_ca.cert.pem"
  cp "$sign_cert" "$dir/permissions_ca.cert.pem"
  if [ -n "$ca_from" ]; then
    # A foreign participant holds a governance signed by its own CA.
    smime_sign "$governance_xml" "$dir/governance.p7s"
  else
    cp "$keystore/enclaves/governance.p7s" "$dir/governance.p7s"
  fi
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$enclave">
      <subject_name>CN=$enclave</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
EOF
    cat
    cat <<EOF
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/permissions.xml"
  smime_sign "$dir/permissions.xml" "$dir/permissions.p7s"
  echo "  $enclave"
}

rule() { # allow|deny, then "publish"/"subscribe" lists as P:topic S:topic
  local kind=$1; shift
  local pub=() sub=() a
  for a in "$@"; do
    case "$a" in P:*) pub+=("${a#P:}") ;; S:*) sub+=("${a#S:}") ;; esac
  done
  echo "      <${kind}_rule>"
  echo "        <domains><id>$domain</id></domains>"
  if [ ${#pub[@]} -gt 0 ]; then echo "        <publish>"; topics_xml "${pub[@]}"; echo "        </publish>"; fi
  if [ ${#sub[@]} -gt 0 ]; then echo "        <subscribe>"; topics_xml "${sub[@]}"; echo "        </subscribe>"; fi
  echo "      </${kind}_rule>"
}

vessel_nodes="sensor_bridge cg_reducer planner drift_estimator deviation_alarm track_controller vessel_link traffic_monitor safety_monitor"
all_sub=()
for v in "${vessels[@]}"; do all_sub+=("S:rt$v/*"); done
all_sub+=(S:rt/diagnostics)
for t in "${ros_sub[@]}"; do all_sub+=("S:$t"); done
ros_p=()
for t in "${ros_pub[@]}"; do ros_p+=("P:$t"); done

echo "make-keystore: enclaves in $keystore/enclaves (CA: $sign_cert)" >&2
for v in "${vessels[@]}"; do
  [ $shore_only -eq 0 ] || break
  ns=${v%/}
  for n in $vessel_nodes; do
    deny=("P:rt$ns/shore/*")
    # Only vessel-link, the one door from shore, gives the orders the vessel obeys.
    [ "$n" = vessel_link ] || deny+=("P:rt$ns/control/command" "P:rt$ns/alarms/ack" "P:rt$ns/plan/route")
    {
      rule deny "${deny[@]}"
      rule allow "P:rt$ns/*" P:rt/diagnostics "${ros_p[@]}" "S:rt$ns/*" S:rt/diagnostics "${ros_sub[@]/#/S:}"
    } | make_enclave "$ns/$n"
  done
  {
    rule deny "P:rt$ns/shore/*"
    rule allow "P:rt$ns/*" P:rt/clock P:rt/diagnostics "${ros_p[@]}" "S:rt$ns/*" S:rt/diagnostics "${ros_sub[@]/#/S:}"
  } | make_enclave "$ns/vessel_sim"
  rule allow P:rt/diagnostics "${ros_p[@]}" "${all_sub[@]}" | make_enclave "$ns/bag_recorder"
  rule allow "P:rt$ns/*" P:rt/clock P:rt/diagnostics "${ros_p[@]}" "${all_sub[@]}" | make_enclave "$ns/bag_player"
done
for p in "${posts[@]}"; do
  shore_p=()
  for v in "${vessels[@]}"; do shore_p+=("P:rt${v%/}/shore/*"); done
  rule allow "${shore_p[@]}" "${ros_p[@]}" "${all_sub[@]}" | make_enclave "/shore/$p"
done
for o in "${observers[@]}"; do
  rule allow "${ros_p[@]}" "${all_sub[@]}" | make_enclave "/shore/$o"
done
