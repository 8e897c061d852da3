"""An in-process stand-in for ROS topics and services, stepped by the sim clock.

Nodes only ever see a Port (publish, subscribe, advertise, call), so the same nodes can be put on
real ROS later. Messages published during a step are delivered in publication order by `spin`,
which keeps every run deterministic.
"""

from __future__ import annotations

from collections import defaultdict, deque
from typing import Any
from collections.abc import Callable


class Bus:
    def __init__(self):
        self._subscribers: dict[str, list[Callable[[dict], None]]] = defaultdict(list)
        self._services: dict[str, Callable[[dict], Any]] = {}
        self._queue: deque[tuple[str, dict]] = deque()
        self.delivered = 0

    def port(self, node: str) -> Port:
        return Port(self, node)

    def spin(self, limit: int = 10_000) -> None:
        """Deliver every queued message. Nodes that keep answering each other without end are a
        bug in the nodes, not something to stop quietly at: more than `limit` deliveries in one
        spin raise."""
        delivered = 0
        while self._queue:
            if delivered >= limit:
                raise RuntimeError(f"the bus delivered {limit} messages in one step without emptying: "
                                   "two nodes are publishing to each other without end")
            topic, message = self._queue.popleft()
            for callback in self._subscribers[topic]:
                callback(message)
            delivered += 1
        self.delivered += delivered


class Port:
    __slots__ = ("bus", "node")

    def __init__(self, bus: Bus, node: str):
        self.bus = bus
        self.node = node

    def publish(self, topic: str, message: dict) -> None:
        self.bus._queue.append((topic, message))

    def subscribe(self, topic: str, callback: Callable[[dict], None]) -> None:
        self.bus._subscribers[topic].append(callback)

    def advertise(self, service: str, handler: Callable[[dict], Any]) -> None:
        self.bus._services[service] = handler

    def call(self, service: str, request: dict) -> Any:
        return self.bus._services[service](request)
