#!/usr/bin/env bash
# Makes the DDS Security files of one plant (docs/dds.md, "Who may fire a valve"): a CA, an
# identity per participant and the signed governance and permissions documents, so that only the
# controller's identity may write ValveSetpoint and PulsePlan.
#
# Usage: tools/make-dds-security.sh OUTDIR
#
# Writes into OUTDIR (created if needed; existing files of these names are replaced):
#   ca.pem, ca.key            one ECDSA P-256 CA, both identity CA and permissions CA
#   controller.pem/.key       identity certificates (signed by the CA) and their private keys
#   valves.pem/.key           (CN = controller, valves, monitor; O = pinblast, C = NL)
#   monitor.pem/.key
#   governance.xml / .p7s     the domain's rules (the .p7s, signed by the CA, is what DDS reads):
#                             no unauthenticated participant, join access control, discovery and
#                             liveliness encrypted, every pinblast topic read- and write-access
#                             controlled with its metadata and data encrypted, domains 0..230
#   <identity>-permissions.xml / .p7s
#                             each identity's grant, signed by the CA:
#     controller  publishes ValveSetpoint, PulsePlan, ControllerStatus; subscribes ValveState,
#                 TransportMeasurement
#     valves      publishes ValveState, TransportMeasurement; subscribes ValveSetpoint,
#                 PulsePlan, ControllerStatus
#     monitor     subscribes to all five, publishes nothing
#   any other topic and any other action is denied (<default>DENY</default>)
#
# Apart from the keys, the signatures and the certificates' validity (from the moment they are
# made, 20 years), every file is the same on every run. About 0.5 s of CPU (openssl only).
#
# The traps of Cyclone DDS 0.10.2's plugins that this script avoids (checked): the documents must
# be S/MIME signed with `-text` (without it, or in DER, they are refused); the subject names in
# the permissions are written without spaces after the commas ("C=NL,O=pinblast,CN=controller"),
# else no grant matches. The CA's key stays here for the next run; on a plant keep it offline.
set -euo pipefail

if [ $# -ne 1 ] || [ "${1:0:1}" = "-" ]; then
  echo "usage: $0 OUTDIR" >&2
  exit 2
fi
out=$1
mkdir -p "$out"
cd "$out"
umask 077

# The topics as interfaces/dds/topics.hpp names them.
setpoint=pinblast_ValveSetpoint
plan=pinblast_PulsePlan
state=pinblast_ValveState
measurement=pinblast_TransportMeasurement
status=pinblast_ControllerStatus

subject() { echo "C=NL,O=pinblast,CN=$1"; }

# One openssl configuration, so the system's openssl.cnf adds nothing of its own.
cat > openssl.cnf <<'EOF'
[req]
distinguished_name = dn
prompt = no
[dn]
[ca]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[identity]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

new_key ca.key
openssl req -config openssl.cnf -new -x509 -key ca.key -subj "/C=NL/O=pinblast/CN=pinblast CA" \
  -set_serial 1 -days 7305 -sha256 -extensions ca -out ca.pem

serial=2
for id in controller valves monitor; do
  new_key "$id.key"
  openssl req -config openssl.cnf -new -key "$id.key" -subj "/C=NL/O=pinblast/CN=$id" -out "$id.csr"
  openssl x509 -req -in "$id.csr" -CA ca.pem -CAkey ca.key -set_serial $serial -days 7305 \
    -sha256 -extfile openssl.cnf -extensions identity -out "$id.pem" 2>/dev/null
  rm -f "$id.csr"
  serial=$((serial + 1))
done

domains='<domains><id_range><min>0</min><max>230</max></id_range></domains>'

# A topic rule: authenticated, access-controlled both ways, metadata and data encrypted.
topic_rule() {
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
}

{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
  for t in $setpoint $plan $state $measurement $status; do topic_rule $t; done
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} > governance.xml

# topics TOPIC...: the <topics> element of a rule.
topics() {
  echo -n "<topics>"
  for t in "$@"; do echo -n "<topic>$t</topic>"; done
  echo -n "</topics>"
}

# permissions ID "PUBLISHED TOPICS" "SUBSCRIBED TOPICS": the grant of one identity, in every
# partition (the plant's partition comes from its configuration).
permissions() {
  local id=$1 publish=$2 subscribe=$3
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$id">
      <subject_name>$(subject "$id")</subject_name>
      <validity><not_before>2024-01-01T00:00:00</not_before><not_after>2044-01-01T00:00:00</not_after></validity>
      <allow_rule>
        $domains
EOF
    # shellcheck disable=SC2086
    [ -n "$publish" ] && echo "        <publish>$(topics $publish)<partitions><partition>*</partition></partitions></publish>"
    # shellcheck disable=SC2086
    [ -n "$subscribe" ] && echo "        <subscribe>$(topics $subscribe)<partitions><partition>*</partition></partitions></subscribe>"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$id-permissions.xml"
}

permissions controller "$setpoint $plan $status" "$state $measurement"
permissions valves "$state $measurement" "$setpoint $plan $status"
permissions monitor "" "$setpoint $plan $state $measurement $status"

for doc in governance controller-permissions valves-permissions monitor-permissions; do
  openssl smime -sign -text -in "$doc.xml" -out "$doc.p7s" -signer ca.pem -inkey ca.key
done
echo "made in $(pwd): ca.pem, {controller,valves,monitor}.{pem,key}, governance.p7s," \
  "{controller,valves,monitor}-permissions.p7s"
