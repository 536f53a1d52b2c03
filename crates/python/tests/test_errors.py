"""Errors: the exception types and the CLI's wording."""

import pytest

import c3dcut


def test_missing_file_is_file_not_found(tmp_path):
    missing = tmp_path / "nope.c3d"
    with pytest.raises(FileNotFoundError) as e:
        c3dcut.open(missing)
    assert e.value.filename == str(missing)


def test_a_folder_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        c3dcut.open(tmp_path)


def test_not_c3d_is_a_c3d_error_with_offset_and_path(tmp_path):
    bad = tmp_path / "notes.c3d"
    bad.write_bytes(b"x" * 600)
    with pytest.raises(c3dcut.C3dError) as e:
        c3dcut.open(bad)
    assert isinstance(e.value, ValueError)
    assert e.value.offset == 1 and e.value.path == str(bad)
    assert str(e.value).startswith(f"{bad}: expected the C3D key 0x50 in header byte 1")


def test_truncated_file_is_a_c3d_error_at_the_end(sample, tmp_path):
    cut = tmp_path / "truncated.c3d"
    cut.write_bytes(sample.read_bytes()[:700])
    with pytest.raises(c3dcut.C3dError) as e:
        c3dcut.open(cut)
    assert isinstance(e.value.offset, int) and 512 <= e.value.offset <= 700
    at = e.value.offset
    assert f"at byte {at}" in str(e.value) or f"at byte {at:#x}" in str(e.value)


def test_c3d_error_defaults():
    assert issubclass(c3dcut.C3dError, ValueError)
    assert c3dcut.C3dError.offset is None and c3dcut.C3dError.path is None


def test_frames_outside_the_file(sample):
    f = c3dcut.open(sample)
    msg = f"{sample}: frames 0..10 are not within the file's frames 1..2500"
    with pytest.raises(ValueError, match="^" + msg.replace(".", r"\.") + "$"):
        f.points(frames=(0, 10))
    with pytest.raises(ValueError, match="frames 20..10 are not within"):
        c3dcut.crop(sample, "x.c3d", (20, 10))


def test_unknown_names(sample):
    f = c3dcut.open(sample)
    with pytest.raises(ValueError, match='no marker "LFNI"'):
        f.points(["LFIN", "LFNI"])
    with pytest.raises(ValueError, match='no analog channel "FZ"'):
        f.analogs("FZ")


def test_wrong_types_are_type_errors(sample):
    f = c3dcut.open(sample)
    with pytest.raises(TypeError):
        f.points(frames=5)
    with pytest.raises(TypeError):
        f.points(markers=3)
    with pytest.raises(TypeError):
        c3dcut.open(42)


def test_bad_convert_options_name_the_possible_values(sample, tmp_path):
    with pytest.raises(ValueError, match=r"invalid value 'vax' for 'processor' \[possible values: intel, dec, mips\]"):
        c3dcut.convert(sample, tmp_path / "o.c3d", processor="vax")
    with pytest.raises(ValueError, match=r"\[possible values: int16, float32\]"):
        c3dcut.convert(sample, tmp_path / "o.c3d", storage="float64")


def test_never_writes_over_its_input(sample, tmp_path):
    copy = tmp_path / "in.c3d"
    copy.write_bytes(sample.read_bytes())
    with pytest.raises(ValueError, match="refusing to write over an input file"):
        c3dcut.crop(copy, copy, (1, 10))
    assert copy.read_bytes() == sample.read_bytes()
    assert list(tmp_path.iterdir()) == [copy], "no temporary file left behind"
