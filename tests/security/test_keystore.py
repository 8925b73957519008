"""tools/dive-keystore: layout, check, make-bad, rotate, add, and the documents as Cyclone DDS enforces them.

Runs under pytest (Debian python3-pytest) or on its own (`python3 test_keystore.py`, what ctest does, so an
interpreter without pytest still runs every test). The Cyclone half needs the keystore_smoke program
(tests/security/keystore_smoke.c): path in env KEYSTORE_SMOKE, which ctest sets; without it those tests say
SKIPPED. Every keystore is made in a temporary directory.
"""
import atexit
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
TOOL = os.path.join(ROOT, "tools", "dive-keystore")
TOPICS_HEADER = os.path.join(ROOT, "common", "dds", "dive_topics.hpp")
SMOKE = os.environ.get("KEYSTORE_SMOKE", "")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from dive.domain import claim_domain  # noqa: E402

STATE, COMMAND, REFERENCE = "dive/vehicle_state", "dive/hydroplane_command", "dive/depth_reference"
STATUS, EVENT, REQUEST, PLANT_STATUS = ("dive/autopilot_status", "dive/supervisor_event",
                                        "dive/operator_request", "dive/plant_status")
TOPICS = [STATE, COMMAND, REFERENCE, STATUS, EVENT, REQUEST, PLANT_STATUS]
# Who may write what: the contract (issue 10), written out here independently of the tool.
WRITERS = {
    STATE: {"plant"}, PLANT_STATUS: {"plant"}, COMMAND: {"autopilot"},
    REFERENCE: {"operator", "watchdog"}, REQUEST: {"operator"}, STATUS: {"autopilot"}, EVENT: {"watchdog"},
}
# The command partition only the watchdog's grant may write (config/qos.yaml command_backup/override): the
# default partition above is the autopilot's alone.
WATCHDOG_PARTITION_WRITERS = {f"{COMMAND}@watchdog": {"watchdog"}}
SERVICES = ["plant", "autopilot", "watchdog", "recorder"]
ENCLAVE_FILES = ["cert.pem", "key.pem", "permissions.xml", "permissions.p7s", "identity_ca.cert.pem",
                 "permissions_ca.cert.pem", "governance.p7s"]
# make-bad KIND -> the file `check` must name.
BAD_FILE = {"expired": "cert.pem", "not-yet-valid": "cert.pem", "wrong-ca": "cert.pem",
            "foreign-permissions": "permissions.p7s", "missing-key": "key.pem"}
SMOKE_ENV = dict(os.environ, CYCLONEDDS_URI=f"file://{ROOT}/config/cyclonedds.xml",
                 DIVE_DDS_AUTODETERMINE="false", DIVE_DDS_INTERFACE="lo")
_domain = []
_tmp_dirs = []
atexit.register(lambda: [shutil.rmtree(d, ignore_errors=True) for d in _tmp_dirs])


def tmp_dir(prefix):
    d = tempfile.mkdtemp(prefix=prefix)
    _tmp_dirs.append(d)
    return d


class Skipped(Exception):
    pass


def skip(reason):
    try:
        import pytest
        pytest.skip(reason)
    except ImportError:
        raise Skipped(reason)


def run(*args, expect=0):
    r = subprocess.run([TOOL, *args], capture_output=True, text=True, timeout=120)
    assert r.returncode == expect, f"dive-keystore {' '.join(args)}: rc {r.returncode} (want {expect})\n" \
                                   f"stdout:\n{r.stdout}\nstderr:\n{r.stderr}"
    return r


_template = []


def fresh_keystore():
    """A new keystore dir (a copy of one made once per run: init takes ~1.5 s)."""
    if not _template:
        d = tmp_dir("dive-ks-template-")
        run("init", os.path.join(d, "ks"))
        _template.append(os.path.join(d, "ks"))
    dst = os.path.join(tmp_dir("dive-ks-"), "ks")
    shutil.copytree(_template[0], dst)
    return dst


def smoke(ks, enclave, checks):
    """Runs keystore_smoke; returns (rc, output)."""
    if not SMOKE:
        skip("KEYSTORE_SMOKE not set (ctest sets it to the keystore_smoke binary)")
    if not _domain:
        _domain.append(claim_domain())
    r = subprocess.run([SMOKE, ks, enclave, str(_domain[0]), *checks], capture_output=True, text=True,
                       timeout=60, env=SMOKE_ENV)
    return r.returncode, r.stdout + r.stderr


def serial_of(cert):
    return subprocess.run(["openssl", "x509", "-in", cert, "-noout", "-serial"], capture_output=True, text=True,
                          check=True).stdout.strip()


def permissions_tree(ks, name):
    return ET.parse(os.path.join(ks, "enclaves", name, "permissions.xml")).getroot()


def granted(ks, name, kind):
    """Topics under <publish> or <subscribe> of the enclave's permissions."""
    return {t.text for k in permissions_tree(ks, name).iter(kind) for t in k.iter("topic")}


# --- tests -----------------------------------------------------------------------------------------------

def test_topic_names_match_header():
    header = set(re.findall(r'topic_name = "([^"]+)"', open(TOPICS_HEADER).read()))
    tool = set(re.findall(r'^readonly T_[A-Z_]+=(\S+)$', open(TOOL).read(), re.M))
    assert header == tool == set(TOPICS), f"header {sorted(header)} tool {sorted(tool)}"


def test_fresh_keystore_layout_and_check():
    ks = fresh_keystore()
    for f in ["public/identity_ca.cert.pem", "public/permissions_ca.cert.pem", "public/governance.xml",
              "public/governance.p7s", "private/identity_ca.key.pem", "private/permissions_ca.key.pem"]:
        assert os.path.isfile(os.path.join(ks, f)), f
    assert sorted(os.listdir(os.path.join(ks, "enclaves"))) == sorted(SERVICES + ["operator"])
    for name in SERVICES + ["operator"]:
        for f in ENCLAVE_FILES:
            assert os.path.isfile(os.path.join(ks, "enclaves", name, f)), f"{name}/{f}"
        assert os.stat(os.path.join(ks, "enclaves", name, "key.pem")).st_mode & 0o777 == 0o600
        subject = subprocess.run(["openssl", "x509", "-in", os.path.join(ks, "enclaves", name, "cert.pem"),
                                  "-noout", "-subject", "-nameopt", "RFC2253,-dn_rev"],
                                 capture_output=True, text=True, check=True).stdout.strip()
        assert subject == f"subject=CN={name},O=dive"
        assert permissions_tree(ks, name).find("permissions/grant/subject_name").text == f"CN={name},O=dive"
    for key in ["identity_ca.key.pem", "permissions_ca.key.pem"]:
        assert os.stat(os.path.join(ks, "private", key)).st_mode & 0o777 == 0o600
    r = run("check", ks)
    assert "all good" in r.stdout
    for name in SERVICES + ["operator"]:
        assert f"enclaves/{name}/cert.pem" in r.stdout


def test_init_keeps_an_existing_keystore_unless_forced():
    ks = fresh_keystore()
    ca = os.path.join(ks, "public", "identity_ca.cert.pem")
    before = open(ca).read()
    r = run("init", ks)
    assert "left unchanged" in r.stderr
    assert open(ca).read() == before
    run("init", "--force", ks)
    assert open(ca).read() != before
    run("check", ks)


def test_every_bad_credential_fails_check_naming_the_file():
    for kind, bad_file in BAD_FILE.items():
        ks = fresh_keystore()
        run("make-bad", ks, kind, "plant")
        path = os.path.join(ks, "enclaves", "plant", bad_file)
        for args in (["check", ks, "plant"], ["check", ks]):
            r = run(*args, expect=2)
            assert f"BAD  {path}:" in r.stderr, f"{kind}: {r.stderr}"
        run("check", ks, "autopilot")  # the others are untouched


def test_bad_credentials_are_refused_by_cyclone():
    for kind in BAD_FILE:
        ks = fresh_keystore()
        run("make-bad", ks, kind, "plant")
        rc, out = smoke(ks, "plant", [f"w:{STATE}=allow"])
        assert rc == 2 and "refused" in out, f"{kind}: rc {rc}\n{out}"


def test_make_bad_creates_a_missing_enclave_first():
    ks = fresh_keystore()
    run("make-bad", ks, "expired", "stale")
    r = run("check", ks, "stale", expect=2)
    assert "expired" in r.stderr and "enclaves/stale/cert.pem" in r.stderr


def test_rotate_new_key_and_serial_same_permissions():
    ks = fresh_keystore()
    d = os.path.join(ks, "enclaves", "watchdog")
    serial, key = serial_of(os.path.join(d, "cert.pem")), open(os.path.join(d, "key.pem")).read()
    rules = lambda: re.sub(r"<validity>.*?</validity>", "", open(os.path.join(d, "permissions.xml")).read(),  # noqa: E731
                           flags=re.S)
    rules_before, p7s_before = rules(), open(os.path.join(d, "permissions.p7s")).read()
    run("rotate", ks, "watchdog")
    assert serial_of(os.path.join(d, "cert.pem")) != serial
    assert open(os.path.join(d, "key.pem")).read() != key
    assert os.stat(os.path.join(d, "key.pem")).st_mode & 0o777 == 0o600
    assert rules() == rules_before
    assert open(os.path.join(d, "permissions.p7s")).read() != p7s_before  # re-signed
    run("check", ks)
    if SMOKE:
        rc, out = smoke(ks, "watchdog", [f"w:{EVENT}=allow", f"w:{STATE}=deny"])
        assert rc == 0, out


def test_add_operator_and_observer():
    ks = fresh_keystore()
    run("add", ks, "alice", "--role", "operator")
    run("add", ks, "eve", "--role", "observer")
    run("add", ks, "alice", "--role", "operator", expect=1)  # no silent overwrite
    run("add", ks, "mallory", "--role", "plant", expect=1)  # only operator|observer
    run("check", ks)
    assert REFERENCE in granted(ks, "alice", "publish")
    assert granted(ks, "alice", "publish") == {REFERENCE, REQUEST}
    assert not list(permissions_tree(ks, "eve").iter("publish"))
    assert granted(ks, "eve", "subscribe") == set(TOPICS)
    bob = os.path.join(tmp_dir("dive-ks-"), "ks")  # rotate --role: the role's rules replace the enclave's
    shutil.copytree(ks, bob)
    run("rotate", bob, "eve", "--role", "operator")
    assert granted(bob, "eve", "publish") == {REFERENCE, REQUEST}
    run("check", bob, "eve")
    if not SMOKE:
        skip("KEYSTORE_SMOKE not set: documents checked, Cyclone enforcement not")
    rc, out = smoke(ks, "alice", [f"w:{REFERENCE}=allow", f"w:{COMMAND}=deny", f"r:{STATE}=allow"])
    assert rc == 0, out
    rc, out = smoke(ks, "eve", [f"w:{t}=deny" for t in TOPICS] + [f"r:{t}=allow" for t in TOPICS])
    assert rc == 0, out


def test_write_permission_matrix_enforced_by_cyclone():
    ks = fresh_keystore()
    for name in SERVICES + ["operator"]:
        checks = [f"w:{t}={'allow' if name in writers[t] else 'deny'}"
                  for writers in (WRITERS, WATCHDOG_PARTITION_WRITERS) for t in writers]
        rc, out = smoke(ks, name, checks)
        assert rc == 0, f"{name}:\n{out}"
    for name in ["recorder", "operator"]:  # they read everything
        rc, out = smoke(ks, name, [f"r:{t}=allow" for t in TOPICS])
        assert rc == 0, f"{name}:\n{out}"
    rc, out = smoke(ks, "plant", [f"r:{REQUEST}=deny", "w:someone/elses_topic=deny"])  # default DENY
    assert rc == 0, out


def test_secured_exchange_between_processes():
    """Handshake, key exchange and the encrypted data path work between two enclaves of one keystore; a
    participant without credentials and one with a self-consistent keystore of its own get nothing."""
    ks, foreign = fresh_keystore(), os.path.join(tmp_dir("dive-ks-foreign-"), "ks")
    run("init", foreign)
    if not SMOKE:
        skip("KEYSTORE_SMOKE not set (ctest sets it to the keystore_smoke binary)")
    if not _domain:
        _domain.append(claim_domain())
    sample = f"{STATE}=4242"
    outsiders = [subprocess.Popen([SMOKE, k, e, str(_domain[0]), f"none:{sample}:6"], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, env=SMOKE_ENV)
                 for k, e in ((ks, "-"), (foreign, "operator"))]
    operator = subprocess.Popen([SMOKE, ks, "operator", str(_domain[0]), f"recv:{sample}:30"], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, env=SMOKE_ENV)
    rc, out = smoke(ks, "plant", [f"send:{sample}:30"])
    assert rc == 0, out
    out_op = operator.communicate(timeout=60)[0]
    assert operator.returncode == 0 and "received" in out_op, out_op
    for p in outsiders:
        out_p = p.communicate(timeout=60)[0]
        assert p.returncode == 0 and "not received" in out_p, out_p


def test_governance():
    ks = fresh_keystore()
    root = ET.parse(os.path.join(ks, "public", "governance.xml")).getroot()
    rule = root.find("domain_access_rules/domain_rule")
    assert (rule.find("domains/id_range/min").text, rule.find("domains/id_range/max").text) == ("0", "230")
    assert rule.find("allow_unauthenticated_participants").text == "false"
    assert rule.find("enable_join_access_control").text == "true"
    assert rule.find("discovery_protection_kind").text == "ENCRYPT"
    # Every RTPS message and the liveliness messages signed: nobody without the session keys forges a header,
    # a heartbeat or a liveliness assertion.
    assert rule.find("rtps_protection_kind").text == "SIGN"
    assert rule.find("liveliness_protection_kind").text == "SIGN"
    rules = {r.find("topic_expression").text: r for r in rule.iter("topic_rule")}
    for t in TOPICS + ["*"]:
        r = rules[t]
        assert r.find("enable_read_access_control").text == "true", t
        assert r.find("enable_write_access_control").text == "true", t
        assert r.find("enable_liveliness_protection").text == "true", t
        assert r.find("data_protection_kind").text == "ENCRYPT", t
        assert r.find("metadata_protection_kind").text == "NONE", t
    assert list(rules)[-1] == "*"  # the catch-all last: Cyclone takes the first match


def test_init_protection_options():
    ks = os.path.join(tmp_dir("dive-ks-unsigned-"), "ks")
    run("init", ks, "--rtps-protection", "NONE", "--liveliness-protection", "NONE", "--metadata-protection", "SIGN")
    rule = ET.parse(os.path.join(ks, "public", "governance.xml")).getroot().find("domain_access_rules/domain_rule")
    assert rule.find("liveliness_protection_kind").text == "NONE"
    assert rule.find("rtps_protection_kind").text == "NONE"
    assert {r.find("metadata_protection_kind").text for r in rule.iter("topic_rule")} == {"SIGN"}
    assert {r.find("enable_liveliness_protection").text for r in rule.iter("topic_rule")} == {"false"}
    r = run("init", os.path.join(tmp_dir("dive-ks-bad-"), "ks"), "--metadata-protection", "HMAC", expect=1)
    assert "NONE, SIGN or ENCRYPT" in r.stderr


def test_export_holds_the_enclaves_and_no_ca_keys():
    ks = fresh_keystore()
    out = os.path.join(tmp_dir("dive-ks-export-"), "vehicle")
    run("export", ks, out, "plant", "autopilot")
    assert sorted(os.listdir(out)) == ["enclaves", "public"]
    assert sorted(os.listdir(os.path.join(out, "enclaves"))) == ["autopilot", "plant"]
    assert not [f for _, _, files in os.walk(out) for f in files if f.endswith(".key.pem")]
    run("check", out)                                   # usable as it is
    r = run("rotate", out, "plant", expect=1)           # but no CA key to extend it with
    assert "not a keystore" in r.stderr
    run("export", ks, out, "nosuch", expect=1)


REMOTE_BAD = {  # make-bad kind -> the write its own library must allow (role autopilot, or recorder)
    "remote-foreign-permissions-ca": f"w:{COMMAND}=allow",
    "remote-foreign-identity-ca": f"w:{COMMAND}=allow",
    "remote-ungranted": f"w:{COMMAND}=allow",
}


def test_remote_bad_enclaves_pass_their_own_checks_and_fail_ours():
    for kind, write in REMOTE_BAD.items():
        ks = fresh_keystore()
        run("make-bad", ks, kind, "insider")
        run("check", ks, "insider", expect=2)  # not this keystore's credentials
        rc, out = smoke(ks, "insider", [write])
        assert rc == 0, f"{kind}: its own library refused it: rc {rc}\n{out}"


def test_check_catches_tampering():
    ks = fresh_keystore()
    xml = os.path.join(ks, "enclaves", "recorder", "permissions.xml")
    open(xml, "a").write("<!-- edited -->\n")
    r = run("check", ks, "recorder", expect=2)
    assert f"BAD  {xml}:" in r.stderr
    ks = fresh_keystore()
    gov = os.path.join(ks, "public", "governance.p7s")
    text = open(gov).read().replace("ENCRYPT", "NONE", 1)
    open(gov, "w").write(text)
    r = run("check", ks, expect=2)
    assert f"BAD  {gov}:" in r.stderr


if __name__ == "__main__":
    try:
        import pytest
        sys.exit(pytest.main(["-q", "-rs", "-p", "no:cacheprovider", __file__]))
    except ImportError:
        pass
    failed = skipped = 0
    tests = [(n, f) for n, f in sorted(globals().items()) if n.startswith("test_") and callable(f)]
    for n, f in tests:
        try:
            f()
            print(f"PASS {n}")
        except Skipped as e:
            skipped += 1
            print(f"SKIPPED {n}: {e}")
        except Exception as e:  # noqa: BLE001  (report every failure, then exit 1)
            failed += 1
            print(f"FAIL {n}: {type(e).__name__}: {e}")
    print(f"{len(tests) - failed - skipped} passed, {failed} failed, {skipped} skipped (no pytest: built-in runner)")
    sys.exit(1 if failed else 0)
