"""Mode and Reason names come from the IDL enums, in wire order."""
import pytest

from dive import names

IDL = """
module dive {
  enum Mode {
    MODE_NOMINAL,                 // the law drives
    MODE_BACKUP,  /* backup */
    MODE_SAFE
  };
  enum Other { OTHER_A, OTHER_B };
};
"""


def test_members_in_declaration_order_without_comments():
    assert names.enum_members("Mode", IDL) == ["MODE_NOMINAL", "MODE_BACKUP", "MODE_SAFE"]
    assert names.enum_members("Other", IDL) == ["OTHER_A", "OTHER_B"]


def test_unknown_enum_is_an_error():
    with pytest.raises(LookupError):
        names.enum_members("Missing", IDL)


def test_wire_values_of_the_real_idl():
    # The watchdog's modes and the reasons dive-record writes as integers (supervisor_event.csv).
    assert names.MODES == ["NOMINAL", "BACKUP", "SAFE"]
    assert names.REASONS[0] == "NONE"
    assert names.REASONS.index("TRACKING_ERROR") == 5
    assert len(set(names.REASONS)) == len(names.REASONS)
