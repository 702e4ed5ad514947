"""What ``strider sim walk --out DIR`` writes: the recording, the summary and the figures.

- ``DIR/walk.mcap``: every telemetry record of the run, written with the host recorder's
  format (:class:`host.mcap_writer.TelemetryMcapWriter`: JSON and raw channels, the schema
  description, ``strider.recording`` / ``strider.gait`` / summary metadata), so ``strider plot``
  and ``strider replay`` read it like a recording made over Zenoh;
- ``DIR/summary.json``: the walk's summary (the ``--json`` object);
- the figures of :func:`host.plots.make_plots` read back from that file (``top_view.png``,
  ``dcm_cop_time.png``, ``step_durations.png``, ``joint_currents.png``, ``cycle_timing.png``),
  the top view redrawn with the applied pushes as arrows at the CoM where each began (the
  robot only knows the pushes it detected; the experimenter knows what it applied).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from host import mcap_format as fmt
from host.errors import RecordingError
from host.labels import robot_labels
from host.mcap_writer import TelemetryMcapWriter
from host.plot_walk import top_view
from host.plots import make_plots
from host.recording import Recording, load_recording
from tools.errors import CliError
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.run import WalkRun

RECORDING_NAME = "walk.mcap"
SUMMARY_NAME = "summary.json"
TOP_VIEW_NAME = "top_view.png"


def write_recording(run: WalkRun, config: SimWalkConfig, path: Path, robot: str = "strider"
                    ) -> int:
    """Every record of ``run`` into the MCAP file ``path``; its size [bytes]."""
    gait = config.walking.gait
    metadata = {
        fmt.METADATA_RECORDING: {"source": "strider sim walk (in-process lockstep, whole stack)",
                                 "timing": str(config.timing), "seed": str(config.seed)},
        fmt.METADATA_GAIT: {"single_support_s": str(gait.single_support_s),
                            "double_support_s": str(gait.double_support_s)},
    }
    writer = TelemetryMcapWriter(path, f"strider/{robot}/telemetry", metadata)
    description = run.schema.description_bytes()
    try:
        for data in run.records:
            writer.write(run.schema, data, description)
    finally:
        size = writer.close({"steps_taken": str(run.result.steps_taken),
                             "fell": str(run.result.fell).lower()})
    return size


def annotated_top_view(recording: Recording, run: WalkRun, config: SimWalkConfig, path: Path
                       ) -> None:
    """The host's top view plus an arrow per applied push, at the CoM when it began."""
    schema = recording.schema
    figure = top_view(recording, robot_labels(schema.joint_count, schema.chain_count))
    ax = figure.axes[0]
    records = recording.records
    time_s = records["time_ns"] * 1e-9
    com = records["com_position_in_world_m"]
    for i, (push, onset) in enumerate(zip(config.pushes, run.result.push_onsets_s, strict=True)):
        if onset is None or run.walk_start_s is None:
            continue
        t = onset + run.walk_start_s
        x, y = float(np.interp(t, time_s, com[:, 0])), float(np.interp(t, time_s, com[:, 1]))
        length = 0.1 * push.force_n / 100.0  # 0.1 m per 100 N
        ax.annotate("", xy=(x, y), xytext=(x - length * math.cos(push.direction_rad),
                                           y - length * math.sin(push.direction_rad)),
                    arrowprops={"arrowstyle": "-|>", "color": "tab:purple", "linewidth": 2.0})
        ax.plot([], [], color="tab:purple", linewidth=2.0,
                label="push applied" if i == 0 else None)
        ax.annotate(f"{push.force_n:g} N, {push.duration_s:g} s", (x, y),
                    textcoords="offset points", xytext=(-40, -18), fontsize=8,
                    color="tab:purple")
    r = run.result
    ax.set_title(f"strider sim walk: {r.timing} timing, seed {r.seed}: {r.steps_taken}/"
                 f"{r.steps_planned} steps, {'fell' if r.fell else 'no fall'}, RMS CoP error "
                 f"{r.rms_cop_error_m:.4f} m")
    ax.legend(loc="upper left", fontsize=8, ncols=6)
    figure.savefig(path, dpi=110)


def summary_json(run: WalkRun, config_file: str | None = None) -> dict[str, object]:
    """The ``--json`` object: the walk's result and the ``--config`` file (null: none)."""
    return {**run.result.as_json(), "config_file": config_file}


def write_outputs(run: WalkRun, config: SimWalkConfig, out_dir: str | Path,
                  config_file: str | None = None) -> list[Path]:
    """Recording, summary and figures into ``out_dir`` (created); the paths written.
    ``config_file``: the ``--config`` file the walk's configuration came from (in the
    summary)."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        summary = out / SUMMARY_NAME
        summary.write_text(json.dumps(summary_json(run, config_file), indent=1) + "\n")
        mcap = out / RECORDING_NAME
        write_recording(run, config, mcap)
        recording = load_recording(mcap)
        figures = make_plots(recording, out)
        annotated_top_view(recording, run, config, out / TOP_VIEW_NAME)
    except OSError as exc:
        raise CliError(f"--out {out}: cannot write: {exc.strerror}") from None
    except RecordingError as exc:
        raise CliError(f"--out {out}: {exc}") from None
    return [summary, mcap, *figures]
