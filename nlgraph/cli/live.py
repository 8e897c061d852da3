"""`nlgraph run --live`: the run served to Foxglove over its WebSocket on loopback while it runs."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from nlgraph.cli.common import UsageError
from nlgraph.sim.recording import Recorder

if TYPE_CHECKING:
    from nlgraph.sim.mcap import Channels


class LiveView(Recorder):
    """A recorder that also serves what it records to Foxglove as the run goes, paced so that
    `rate` sim seconds pass per wall second (the pacing happens here, never inside the sim)."""

    def __init__(self, mission: str, rate: float, port: int):
        super().__init__(mission)
        import foxglove

        self.context = foxglove.Context()
        try:
            self.server = foxglove.start_server(name="nlgraph", host="127.0.0.1", port=port, context=self.context)
        except RuntimeError as error:  # e.g. the port is taken
            raise UsageError(f"--live: cannot serve on 127.0.0.1:{port} ({error}); choose another --port") from None
        self.rate = rate
        self.channels: Channels | None = None
        self.logged: dict[str, float] = {}
        self.started = time.perf_counter()

    def tick(self, sim, now, frame, pinged, events) -> None:
        from nlgraph.sim.mcap import Channels

        super().tick(sim, now, frame, pinged, events)
        if self.channels is None:
            self.channels = Channels(self.context, sim.world)
            self.channels.start()
        self._publish()
        ahead = now / self.rate - (time.perf_counter() - self.started)
        if ahead > 0:
            time.sleep(ahead)

    def _publish(self) -> None:
        """What the timeline gained since the last tick."""
        from nlgraph.sim.mcap import log_new

        if self.channels is not None and self.timeline is not None:
            self.logged = log_new(self.channels, self.timeline, self.logged)

    def finish(self, sim, result) -> None:
        super().finish(sim, result)
        self._publish()
        self.server.stop()
