"""tools/examples/dive_types.py (the hand-written Python types every Python client uses) against the IDL:
same structs, same members in the same order, same enumerators in the same order. Read with ast, so the
check needs no cyclonedds."""
import ast
import os

from dive import ROOT, idl

DIVE_TYPES = os.path.join(ROOT, "tools", "examples", "dive_types.py")


def python_types():
    """{IDL type name: [field or enumerator names]} of the classes with typename="dive::X"."""
    out = {}
    for node in ast.parse(open(DIVE_TYPES).read()).body:
        if not isinstance(node, ast.ClassDef):
            continue
        typename = next((k.value.value for k in node.keywords if k.arg == "typename"), None)
        fields = [s.target.id for s in node.body if isinstance(s, ast.AnnAssign)]
        fields += [t.id for s in node.body if isinstance(s, ast.Assign) for t in s.targets]
        out[typename.split("::")[-1]] = fields
    return out


def test_structs_and_enums_follow_the_idl():
    text = idl.idl_text()
    want = {**idl.structs(text), **idl.enums(text)}
    assert python_types() == want


def test_idl_parser_on_a_sample():
    text = """
    module m { @appendable struct S { @key string<32> id;  // comment
      double values[2]; uint64 n; };  enum E { E_A, /* x */ E_B }; };"""
    assert idl.structs(text) == {"S": ["id", "values", "n"]}
    assert idl.enums(text) == {"E": ["E_A", "E_B"]}
