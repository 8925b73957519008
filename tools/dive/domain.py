"""A DDS domain id that no other dive test, soak or benchmark on this machine holds.

Each caller takes an exclusive flock on /tmp/dive-dds-domains/<id>.lock and keeps it until it exits
(the kernel drops the lock with the process, so a crash never leaks an id). Tests, soaks and
benchmarks started side by side therefore never discover each other's vehicle, which a pid-derived id
alone could not promise. tests/dds/test_support.hpp and tools/bench-dds.sh claim ids from the same
directory (the C++ tests cannot import this; the directory and the range are the contract).
"""
import fcntl
import os

LOCK_DIR = os.environ.get("DIVE_DOMAIN_LOCK_DIR", "/tmp/dive-dds-domains")
FIRST_ID, LAST_ID = 1, 230  # Cyclone's port mapping (7400 + 250 * id + ...) must stay below 65536
_held = []  # open lock files: closing one would release its id


def claim_domain():
    """Returns a domain id locked for the life of this process; RuntimeError when all are taken."""
    os.makedirs(LOCK_DIR, mode=0o777, exist_ok=True)
    span = LAST_ID - FIRST_ID + 1
    for i in range(span):
        domain = FIRST_ID + (os.getpid() + i) % span
        fd = os.open(os.path.join(LOCK_DIR, f"{domain}.lock"), os.O_CREAT | os.O_RDWR, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        _held.append(fd)
        return domain
    raise RuntimeError(f"no free DDS domain id in {FIRST_ID}..{LAST_ID} (locks in {LOCK_DIR})")
