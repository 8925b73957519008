"""idl/*.idl read once: its structs (members with their types and annotations) and enums, in declaration
order, for the name tables (dive.names), the check of the Python types and their generation: the types of
tools/examples/dive_types.py are generated from the IDL here (python_types), never written by hand.

  PYTHONPATH=tools python3 -m dive.idl --update tools/examples/dive_types.py   # after an IDL change
"""
import argparse
import glob
import os
import re
import sys

from . import ROOT

IDL_DIR = os.path.join(ROOT, "idl")
# The line in a Python module below which everything is python_types()'s output.
GENERATED_MARKER = "# ---- generated from idl/*.idl by tools/dive/idl.py (python3 -m dive.idl --update FILE): do not edit below\n"
# IDL types as the Python `cyclonedds` package spells them (cyclonedds.idl.types); an enum is its class.
PYTHON_TYPES = {"int64": "int64", "uint64": "uint64", "uint32": "uint32", "uint8": "uint8", "double": "float",
                "boolean": "bool"}
STRUCT_EXTENSIBILITY = ("appendable",)  # the struct annotations that have a cyclonedds decorator we import
ANNOTATIONS = r"((?:@\w+(?:\([^)]*\))?\s*)*)"
DECLARATION = re.compile(ANNOTATIONS + r"\b(struct|enum)\s+(\w+)\s*\{(.*?)\}\s*;", re.S)
MEMBER = re.compile(ANNOTATIONS + r"(\S.*?)\s+(\w+)\s*((?:\[\s*\d+\s*\])*)$", re.S)


def strip_comments(text):
    return re.sub(r"//[^\n]*|/\*.*?\*/", "", text, flags=re.S)


def idl_text(idl_dir=IDL_DIR):
    return "\n".join(open(p).read() for p in sorted(glob.glob(os.path.join(idl_dir, "*.idl"))))


def annotation_names(text):
    return re.findall(r"@(\w+)", text)


def declarations(text):
    """[(kind "struct" or "enum", name, annotations, body)] in declaration order. A struct's body is its
    members [(annotations, type, name, array dimensions)], an enum's its enumerators."""
    out = []
    for m in DECLARATION.finditer(strip_comments(text)):
        annotations, kind, name, body = annotation_names(m.group(1)), m.group(2), m.group(3), m.group(4)
        if kind == "enum":
            out.append((kind, name, annotations, [n.strip() for n in body.split(",") if n.strip()]))
            continue
        members = []
        for decl in (d.strip() for d in body.split(";")):
            if decl:
                a, type_, member, dims = MEMBER.match(decl).groups()
                members.append((annotation_names(a), " ".join(type_.split()), member,
                                [int(n) for n in re.findall(r"\d+", dims)]))
        out.append((kind, name, annotations, members))
    return out


def enums(text):
    """{enum name: [enumerators]}."""
    return {name: body for kind, name, _, body in declarations(text) if kind == "enum"}


def structs(text):
    """{struct name: [member names]}."""
    return {name: [m[2] for m in body] for kind, name, _, body in declarations(text) if kind == "struct"}


def module_name(text):
    m = re.search(r"\bmodule\s+(\w+)", strip_comments(text))
    if not m:
        raise ValueError("idl: no module: the Python typenames are module::Type")
    return m.group(1)


def python_type(type_, dims, enum_names):
    if type_ in enum_names:
        base = type_
    elif m := re.fullmatch(r"string\s*<\s*(\d+)\s*>", type_):
        base = f"bounded_str[{m.group(1)}]"
    elif type_ in PYTHON_TYPES:
        base = PYTHON_TYPES[type_]
    else:
        raise ValueError(f"idl: no Python mapping for the IDL type '{type_}' (dive.idl.PYTHON_TYPES)")
    for n in reversed(dims):
        base = f"array[{base}, {n}]"
    return base


def python_types(text):
    """The Python `cyclonedds` classes of every struct and enum of `text`, as module source: a struct is an
    IdlStruct dataclass with typename "<module>::<name>" whose fields keep the IDL's order (the CDR layout),
    an enum an IdlEnum whose enumerators keep the IDL's values (0, 1, ... in order)."""
    module = module_name(text)
    decls = declarations(text)
    enum_names = {name for kind, name, _, _ in decls if kind == "enum"}
    blocks = []
    for kind, name, annotations, body in decls:
        if kind == "enum":
            lines = [f'class {name}(IdlEnum, typename="{module}::{name}"):']
            lines += [f"    {enumerator} = {value}" for value, enumerator in enumerate(body)]
            blocks.append(lines)
            continue
        unknown = [a for a in annotations if a not in STRUCT_EXTENSIBILITY]
        if unknown:
            raise ValueError(f"idl: struct {name}: no Python mapping for @{', @'.join(unknown)}")
        lines = ["@dataclass", *(f"@{a}" for a in annotations),
                 f'class {name}(IdlStruct, typename="{module}::{name}"):']
        for member_annotations, type_, member, dims in body:
            lines.append(f"    {member}: {python_type(type_, dims, enum_names)}")
            for a in member_annotations:
                if a != "key":
                    raise ValueError(f"idl: {name}.{member}: no Python mapping for @{a}")
                lines.append(f'    key("{member}")')
        blocks.append(lines)
    return "\n\n\n".join("\n".join(lines) for lines in blocks) + "\n"


def generated_part(source):
    """What follows GENERATED_MARKER in a module's source (None without the marker)."""
    head, marker, generated = source.partition(GENERATED_MARKER)
    return generated if marker else None


def update(path, text):
    """Rewrites what follows GENERATED_MARKER in `path` with python_types(text); True when it changed."""
    source = open(path).read()
    if generated_part(source) is None:
        raise SystemExit(f"{path}: no line '{GENERATED_MARKER.strip()}'")
    head = source.partition(GENERATED_MARKER)[0]
    new = head + GENERATED_MARKER + "\n\n" + python_types(text)
    if new != source:
        with open(path, "w") as f:
            f.write(new)
    return new != source


if __name__ == "__main__":
    p = argparse.ArgumentParser(description="generate the Python types of idl/*.idl")
    p.add_argument("--update", metavar="FILE", help="rewrite FILE below its generated-code marker")
    a = p.parse_args()
    if a.update:
        print(f"{a.update}: {'updated' if update(a.update, idl_text()) else 'already up to date'}")
    else:
        sys.stdout.write(python_types(idl_text()))
