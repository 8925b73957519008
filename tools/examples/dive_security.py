"""The DDS Security participant QoS for one enclave of a dive keystore (tools/dive-keystore layout:
<keystore>/enclaves/<name>/{cert,key}.pem, the CA certificates and the signed documents), the same
dds.sec.* properties the services set (common/dds/security.cpp)."""
import os

from cyclonedds.core import Policy, Qos

PLUGINS = "/usr/lib/x86_64-linux-gnu/libddsc0debian"  # Debian's builtin security plugins


def security_qos(enclave_dir):
    """The dds.sec.* participant properties: the builtin plugins and this enclave's files."""
    f = lambda name: "file:" + os.path.join(os.path.abspath(enclave_dir), name)
    props = {"auth.identity_ca": f("identity_ca.cert.pem"), "auth.identity_certificate": f("cert.pem"),
             "auth.private_key": f("key.pem"), "access.permissions_ca": f("permissions_ca.cert.pem"),
             "access.governance": f("governance.p7s"), "access.permissions": f("permissions.p7s")}
    for plugin, lib, fn in (("auth", "auth", "authentication"), ("access", "ac", "access_control"),
                            ("crypto", "crypto", "crypto")):
        props.update({f"{plugin}.library.path": f"{PLUGINS}/libdds_security_{lib}.so",
                      f"{plugin}.library.init": f"init_{fn}", f"{plugin}.library.finalize": f"finalize_{fn}"})
    return Qos(*[Policy.Property("dds.sec." + k, v) for k, v in props.items()])
