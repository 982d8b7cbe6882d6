"""Engine work as steps on the GUI thread: ``StepRunner`` runs a generator of steps (the Study
tab's study and heat map) as many steps as fit in ``SLICE_S`` per turn of the event loop, so
that every event is handled between two turns; the other way the GUI runs engine work is the
worker (``compute``)."""

from __future__ import annotations

import logging
import time

from PySide6.QtCore import QObject, QTimer, Signal

from ykq_engine import CaseError

_log = logging.getLogger(__name__)

#: steps run per turn of the event loop until this much time has passed
SLICE_S = 0.03


class StepRunner(QObject):
    """Runs a step generator on the GUI thread, ``SLICE_S`` of steps per turn of the event loop.
    ``finished(value, error)``: value the generator's result (None unless it ended); error None,
    a list of problems (a CaseError), "cancelled" or a message."""

    progress = Signal(int, int)
    finished = Signal(object, object)

    def __init__(self, parent=None):
        super().__init__(parent)
        self._steps = None
        self._timer = QTimer(self)
        self._timer.setInterval(0)
        self._timer.timeout.connect(self._tick)

    @property
    def busy(self) -> bool:
        return self._steps is not None

    def start(self, steps) -> None:
        """Run ``steps``; one still running is dropped without a ``finished``."""
        self.stop()
        self._steps = steps
        self._timer.start()

    def cancel(self) -> None:
        if self.busy:
            self.stop()
            self.finished.emit(None, "cancelled")

    def stop(self) -> None:
        """Drop the running generator without a ``finished``."""
        self._timer.stop()
        if self._steps is not None:
            self._steps.close()
        self._steps = None

    def _tick(self) -> None:
        t0 = time.perf_counter()
        step = None
        try:
            while time.perf_counter() - t0 < SLICE_S:
                step = next(self._steps)
        except StopIteration as stop:
            self._end(stop.value, None)
            return
        except CaseError as exc:
            self._end(None, list(exc.problems))
            return
        except Exception as exc:  # an engine failure must not take the window down
            _log.exception("the engine failed on a study")
            self._end(None, f"the engine failed on this study: {type(exc).__name__}: {exc}")
            return
        if step is not None:
            self.progress.emit(*step)

    def _end(self, value, error) -> None:
        self._timer.stop()
        self._steps = None
        self.finished.emit(value, error)
