"""Mode and Reason names as the services put them on the wire, parsed from the IDL enums (idl/*.idl):
the C++ and the tooling read one table. An enumerator MODE_BACKUP is "BACKUP" here, as divectl prints it."""
from . import idl


def enum_members(enum, idl_text):
    """Enumerator names of `enum Name { ... }` in IDL source, in declaration order (their wire values)."""
    found = idl.enums(idl_text)
    if enum not in found:
        raise LookupError(f"no enum {enum} in the IDL")
    return found[enum]


def enum_names(enum, prefix, idl_dir=idl.IDL_DIR):
    """The enum's names without their prefix (MODE_NOMINAL -> NOMINAL), index = wire value."""
    members = enum_members(enum, idl.idl_text(idl_dir))
    bad = [n for n in members if not n.startswith(prefix)]
    if bad:
        raise ValueError(f"enum {enum}: {bad} lack the prefix {prefix}")
    return [n[len(prefix):] for n in members]


MODES = enum_names("Mode", "MODE_")
REASONS = enum_names("Reason", "REASON_")
