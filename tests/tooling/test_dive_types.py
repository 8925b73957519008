"""tools/examples/dive_types.py (the Python types every Python client uses) against the IDL: its generated
part is exactly what dive.idl.python_types makes of idl/*.idl today, and, checked by another route (ast,
so no cyclonedds is needed), it holds the same structs with the same members in the same order and the same
enumerators in the same order. Then the generator itself on a sample IDL."""
import ast
import os

import pytest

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


def test_generated_part_is_the_generators_output_for_todays_idl():
    generated = idl.generated_part(open(DIVE_TYPES).read())
    assert generated is not None, f"{DIVE_TYPES} lost its line {idl.GENERATED_MARKER.strip()!r}"
    assert generated.lstrip("\n") == idl.python_types(idl.idl_text()), \
        "regenerate: PYTHONPATH=tools python3 -m dive.idl --update tools/examples/dive_types.py"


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


SAMPLE = """
module m {
  const uint8 IGNORED = 1;
  enum Colour { COLOUR_RED, COLOUR_GREEN /* two */ };
  @appendable
  struct Sample {
    @key string<8> id;
    int64 stamp_ns;
    double pair[2];
    uint8 grid[2][3];
    boolean on;
    Colour colour;
  };
  struct Plain { uint32 n; };
};"""


def test_python_types_of_a_sample():
    assert idl.python_types(SAMPLE) == '''class Colour(IdlEnum, typename="m::Colour"):
    COLOUR_RED = 0
    COLOUR_GREEN = 1


@dataclass
@appendable
class Sample(IdlStruct, typename="m::Sample"):
    id: bounded_str[8]
    key("id")
    stamp_ns: int64
    pair: array[float, 2]
    grid: array[array[uint8, 3], 2]
    on: bool
    colour: Colour


@dataclass
class Plain(IdlStruct, typename="m::Plain"):
    n: uint32
'''


@pytest.mark.parametrize("idl_text, why", [
    ("module m { struct S { long double x; }; };", "no Python mapping for the IDL type 'long double'"),
    ("module m { @mutable struct S { uint8 x; }; };", "struct S: no Python mapping for @mutable"),
    ("module m { struct S { @optional uint8 x; }; };", r"S\.x: no Python mapping for @optional"),
    ("struct S { uint8 x; };", "no module"),
])
def test_python_types_refuses_what_it_cannot_map(idl_text, why):
    with pytest.raises(ValueError, match=why):
        idl.python_types(idl_text)


def test_update_rewrites_only_below_the_marker(tmp_path):
    module = tmp_path / "types.py"
    module.write_text('"""hand-written head"""\n' + idl.GENERATED_MARKER + "stale\n")
    assert idl.update(str(module), SAMPLE)
    assert module.read_text() == '"""hand-written head"""\n' + idl.GENERATED_MARKER + "\n\n" + idl.python_types(SAMPLE)
    assert not idl.update(str(module), SAMPLE)
    (tmp_path / "unmarked.py").write_text("x = 1\n")
    with pytest.raises(SystemExit, match="no line"):
        idl.update(str(tmp_path / "unmarked.py"), SAMPLE)
