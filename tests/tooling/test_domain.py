"""Domain ids: two claims in one process hold two different ids, each locked in the lock directory."""
import fcntl
import importlib
import os


def test_claims_are_distinct_and_locked(tmp_path, monkeypatch):
    monkeypatch.setenv("DIVE_DOMAIN_LOCK_DIR", str(tmp_path))
    from dive import domain
    domain = importlib.reload(domain)
    a, b = domain.claim_domain(), domain.claim_domain()
    assert a != b and domain.FIRST_ID <= min(a, b) and max(a, b) <= domain.LAST_ID
    fd = os.open(tmp_path / f"{a}.lock", os.O_RDWR)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            locked = False
        except BlockingIOError:
            locked = True
        assert locked  # flock locks are per open file: a second open cannot take it
    finally:
        os.close(fd)
