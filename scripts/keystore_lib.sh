# Shared by make_keystore.sh and make_bad_identity.sh (sourced, not run): how a CA, an
# identity, the governance and a permissions document are made with Debian's openssl.
# Callers set `dir` (the keystore) and define die().

readonly ORG="wildfire-swarm" COUNTRY="US" DAYS=3650
# The text Fast DDS compares a grant's <subject_name> with is the certificate subject printed
# as RFC 2253 (PKIDH.cpp: X509_NAME_print_ex with XN_FLAG_RFC2253), which lists the RDNs
# last-first. A certificate made with /C/O/CN therefore reads CN=...,O=...,C=...; make_cert
# checks that against openssl's own RFC 2253 print.
subject_rfc2253() { echo "CN=$1,O=$ORG,C=$COUNTRY"; }
subject_openssl() { echo "/C=$COUNTRY/O=$ORG/CN=$1"; }

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
  -pkeyopt ec_param_enc:named_curve -out "$1" 2> /dev/null; }

# A self-signed CA (OUT_DIR/BASE.pem, OUT_DIR/BASE.key). digitalSignature is not optional:
# Fast DDS verifies governance and permissions with PKCS7_verify, which checks the signer
# (the permissions CA itself) for S/MIME signing.
make_ca() {  # out_dir base common_name
  local cnf="$1/$2.cnf"
  printf '%s\n' "[req]" "distinguished_name = dn" "x509_extensions = v3" "[dn]" "[v3]" \
    "basicConstraints = critical,CA:TRUE" "keyUsage = critical,keyCertSign,cRLSign,digitalSignature" \
    "subjectKeyIdentifier = hash" > "$cnf"
  new_key "$1/$2.key"
  openssl req -config "$cnf" -new -x509 -key "$1/$2.key" -subj "$(subject_openssl "$3")" \
    -days "$DAYS" -sha256 -out "$1/$2.pem" 2> /dev/null
  rm -f "$cnf"
  chmod 0644 "$1/$2.pem"
}

# OUT_DIR/key.pem and OUT_DIR/cert.pem for NAME, signed by CA_PEM/CA_KEY. With START and
# END (YYYYMMDDHHMMSSZ) the certificate has exactly that validity (openssl ca can set a
# start in the past; openssl x509 in 3.0 cannot), otherwise DAYS from now, made by one
# `openssl req -x509 -CA` (key, request and signature in one process: a 100-UAV keystore
# took 9-12 s instead of 28 s on a 2-core machine).
subject_checked=0
make_cert() {  # out_dir name ca_pem ca_key [start end]
  local out="$1" name="$2" ca_pem="$3" ca_key="$4"
  printf '%s\n' "[req]" "distinguished_name = dn" "x509_extensions = v3" "[dn]" "[v3]" \
    "basicConstraints = critical,CA:FALSE" "keyUsage = critical,digitalSignature,keyAgreement" \
    "subjectKeyIdentifier = hash" "authorityKeyIdentifier = keyid" > "$out/ext"
  if [ $# -ge 6 ]; then
    new_key "$out/key.pem"
    openssl req -new -key "$out/key.pem" -subj "$(subject_openssl "$name")" -out "$out/req.csr" 2> /dev/null
    mkdir "$out/db"
    : > "$out/db/index.txt"
    printf '%s\n' "[ca]" "default_ca = ca_default" "[ca_default]" "database = $out/db/index.txt" \
      "new_certs_dir = $out/db" "serial = $out/db/serial" "default_md = sha256" "policy = any" \
      "unique_subject = no" "[any]" "commonName = supplied" > "$out/db/ca.cnf"
    openssl rand -hex 8 > "$out/db/serial"
    openssl ca -batch -notext -preserveDN -config "$out/db/ca.cnf" -cert "$ca_pem" -keyfile "$ca_key" \
      -startdate "$5" -enddate "$6" -extfile "$out/ext" -extensions v3 -in "$out/req.csr" \
      -out "$out/cert.pem" 2> /dev/null
    rm -rf "$out/db" "$out/req.csr"
  else
    openssl req -config "$out/ext" -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 \
      -pkeyopt ec_param_enc:named_curve -noenc -keyout "$out/key.pem" -subj "$(subject_openssl "$name")" \
      -CA "$ca_pem" -CAkey "$ca_key" -days "$DAYS" -sha256 -out "$out/cert.pem" 2> /dev/null
  fi
  rm -f "$out/ext"
  chmod 0644 "$out/cert.pem"
  # Every subject is made the same way: checking the first of a run is enough.
  [ "$subject_checked" = 1 ] && return 0
  local sn
  sn="$(openssl x509 -in "$out/cert.pem" -noout -subject -nameopt RFC2253)"
  [ "${sn#subject=}" = "$(subject_rfc2253 "$name")" ] ||
    die "$name: certificate subject '${sn#subject=}' is not the grant's '$(subject_rfc2253 "$name")'"
  subject_checked=1
}

# Signs IN as S/MIME text: what Fast DDS reads with SMIME_read_PKCS7 and
# PKCS7_verify(..., PKCS7_TEXT). The signer certificate is embedded (Fast DDS passes no
# certificates of its own) and must chain to the permissions CA.
smime_sign() {  # in out ca_pem ca_key
  openssl smime -sign -text -in "$1" -out "$2" -signer "$3" -inkey "$4" -md sha256 2> /dev/null
  chmod 0644 "$2"
}

write_governance() {  # out rtps_protection_kind
  cat > "$1" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- wildfire-swarm governance, made by scripts/make_keystore.sh; Fast DDS reads the signed copy governance.p7s -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$2</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  chmod 0644 "$1"
}

# Who may do what: the <allow_rule>s of a role's grant come from the topic table
# (dds/topics.cc: which identities write and read each topic, in which partition), printed
# by wildfire_topics (built if missing). uav_I may write uav_state only in partition uav_I,
# which binds the identity to the UAV id, and read only its own radio topic.
keystore_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
topics_bin() {
  local bin="${WILDFIRE_BIN:-$keystore_root/build/bin}/wildfire_topics"
  if [ ! -x "$bin" ]; then
    bash "$keystore_root/scripts/build.sh" --target wildfire_topics > /dev/null ||
      die "cannot build wildfire_topics (scripts/build.sh)"
    bin="$keystore_root/build/bin/wildfire_topics"
  fi
  echo "$bin"
}
rules_for() {  # role
  local bin
  bin="$(topics_bin)" || exit 1
  "$bin" --rules "$1" || die "no permissions for role '$1' (wildfire_topics --rules)"
}

# Fast DDS parses <not_before>/<not_after> as "%Y-%m-%dT%T" and converts them with mktime,
# that is in the process's local time zone, ignoring any zone suffix. A not_before one day
# back keeps a fresh grant valid in every zone; not_after is the certificates' 10 years.
GRANT_NOT_BEFORE="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
GRANT_NOT_AFTER="$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)"
write_permissions() {  # out subject role [not_before not_after]
  local nb="${4:-$GRANT_NOT_BEFORE}" na="${5:-$GRANT_NOT_AFTER}"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<!-- wildfire-swarm permissions, made by scripts/make_keystore.sh; Fast DDS reads the signed copy permissions.p7s -->"
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
    echo '  <permissions>'
    echo "    <grant name=\"$3\">"
    echo "      <subject_name>$2</subject_name>"
    echo "      <validity><not_before>$nb</not_before><not_after>$na</not_after></validity>"
    rules_for "$3"
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$1"
  chmod 0644 "$1"
}
