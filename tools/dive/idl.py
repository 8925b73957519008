"""Struct members and enumerators of idl/*.idl, in declaration order, for the checks that hand-written
copies (tools/examples/dive_types.py) and name tables (dive.names) follow the IDL."""
import glob
import os
import re

from . import ROOT

IDL_DIR = os.path.join(ROOT, "idl")


def strip_comments(text):
    return re.sub(r"//[^\n]*|/\*.*?\*/", "", text, flags=re.S)


def idl_text(idl_dir=IDL_DIR):
    return "\n".join(open(p).read() for p in sorted(glob.glob(os.path.join(idl_dir, "*.idl"))))


def enums(text):
    """{enum name: [enumerators]}."""
    return {m.group(1): [n.strip() for n in m.group(2).split(",") if n.strip()]
            for m in re.finditer(r"\benum\s+(\w+)\s*\{(.*?)\}", strip_comments(text), re.S)}


def structs(text):
    """{struct name: [member names]} (annotations dropped; `type name[N];` gives name)."""
    out = {}
    for m in re.finditer(r"\bstruct\s+(\w+)\s*\{(.*?)\}\s*;", strip_comments(text), re.S):
        members = []
        for decl in m.group(2).split(";"):
            decl = re.sub(r"@\w+(\([^)]*\))?", "", decl).strip()
            if decl:
                members.append(re.match(r".*?(\w+)\s*(\[[^\]]*\])*$", decl, re.S).group(1))
        out[m.group(1)] = members
    return out
