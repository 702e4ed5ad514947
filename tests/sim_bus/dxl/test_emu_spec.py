"""Chain and fault specifications: syntax, errors that name the bad part, seeded builds."""

from __future__ import annotations

import pytest

from sim_bus.dxl import FaultKind, SpecError, build_chains, parse_fault, parse_motors


def test_chains_groups_ranges_and_model_names() -> None:
    specs = parse_motors("h54-200-s500-r:1-3,7;PH54-200-S500-R:4+54024:5")
    assert [s.motors for s in specs] == [
        (
            ("H54-200-S500-R", 1),
            ("H54-200-S500-R", 2),
            ("H54-200-S500-R", 3),
            ("H54-200-S500-R", 7),
        ),
        (("PH54-200-S500-R", 4), ("H54-200-S500-R", 5)),
    ]
    assert specs[0].ids == (1, 2, 3, 7)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("H54-200-S500-R", "chain 1, group 'H54-200-S500-R': expected MODEL:IDS"),
        ("H54-200-S500-R:1;XH54:2", "chain 2, group 'XH54:2': no model named 'XH54'"),
        ("H54-200-S500-R:1-x", "'1-x' is not an ID"),
        ("H54-200-S500-R:5-2", "'5-2' is not an ID or range within 0..252"),
        ("H54-200-S500-R:253", "'253'"),
        ("H54-200-S500-R:1-3+H42-20-S300-R:3", "ID 3 is already on chain 1"),
        ("H54-200-S500-R:1;", "chain 2, group ''"),
    ],
)
def test_bad_motor_specs_name_the_part(text: str, message: str) -> None:
    with pytest.raises(SpecError, match=message.replace("(", r"\(")):
        parse_motors(text)


def test_same_id_on_two_chains_is_two_motors() -> None:
    chains = build_chains(parse_motors("H54-200-S500-R:1;H54-200-S500-R:1"), seed=4)
    assert [c.ids() for c in chains] == [[1], [1]]
    assert chains[0].devices[0] is not chains[1].devices[0]


def test_faults_parse_and_land_on_the_right_chain() -> None:
    assert parse_fault("drop:3,p=0.25,next=4").probability == 0.25
    delay = parse_fault("delay:4,ms=2")
    assert (delay.kind, delay.delay_s) == (FaultKind.DELAY, pytest.approx(0.002))
    assert parse_fault("hwerror:2,bits=0x20").bits == 0x20
    specs = parse_motors("H54-200-S500-R:1,2;H54-200-S500-R:2,3")
    chains = build_chains(specs, faults=[parse_fault("remove:3"), parse_fault("drop:2,chain=2")])
    assert chains[1].faults.rules(3) and chains[1].faults.rules(2)
    assert not chains[0].faults.rules(2)
    with pytest.raises(SpecError, match=r"chains \[1, 2\] hold that ID; add chain=N"):
        build_chains(specs, faults=[parse_fault("drop:2")])
    with pytest.raises(SpecError, match="no chain hold"):
        build_chains(specs, faults=[parse_fault("drop:9")])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("jam:3", "kind 'jam' is not one of drop, corrupt, delay, remove, hwerror"),
        ("drop", "expected KIND:ID"),
        ("drop:300", "expected KIND:ID"),
        ("drop:3,q=1", "option 'q=1' is not KEY=VALUE"),
        ("drop:3,p=lots", "p='lots' is not a number"),
    ],
)
def test_bad_fault_specs_name_the_part(text: str, message: str) -> None:
    with pytest.raises(SpecError, match=message):
        parse_fault(text)


def test_build_is_deterministic_per_seed() -> None:
    def noise(seed: int) -> list[int]:
        (chain,) = build_chains(parse_motors("PH54-200-S500-R:1,2"), seed=seed)
        out = []
        for device in chain.devices:
            device.motor.refresh()
            out.append(device.memory.get("present_current"))
        return out

    assert noise(11) == noise(11)
    assert noise(11) != noise(12)


def test_unsupported_baud_rate_and_return_delay_are_spec_errors() -> None:
    with pytest.raises(SpecError, match=r"chain 1, ID 1: .*12345 bps"):
        build_chains(parse_motors("H54-200-S500-R:1"), baud_bps=12345)
    with pytest.raises(SpecError, match="Return Delay Time 300"):
        build_chains(parse_motors("H54-200-S500-R:1"), return_delay_raw=300)
