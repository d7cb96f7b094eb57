"""The one error hierarchy of thermalsoar.

Every error the project raises on purpose derives from :class:`SoaringError`, so a
caller can catch the family at once and still tell the cases apart.
"""

from __future__ import annotations


class SoaringError(Exception):
    """Base class of every thermalsoar error."""


class ConfigError(SoaringError, ValueError):
    """An option is out of range or of the wrong kind; the message names the option."""


class PlantDivergedError(SoaringError):
    """The flight model produced a non-finite or physically meaningless state.

    Plants raise it instead of returning NaN; the env turns it into a terminal event
    and the plant must be reset before it is stepped again.
    """


class AircraftLoadError(SoaringError):
    """JSBSim could not load the aircraft, a system file or a property it needs."""


class PropertyError(AircraftLoadError):
    """A JSBSim property in the catalogue does not exist in the loaded model."""


class TrainingStoppedError(SoaringError):
    """Training was stopped by a signal before its budget; its model and a resumable
    checkpoint were saved (rerun or ``--resume`` continues it)."""


class LinkTimeoutError(SoaringError):
    """A MAVLink peer did not answer within the allowed time."""


class TrackError(SoaringError, ValueError):
    """A flight log (IGC file, trajectory, SITL or bridge log) is missing, unreadable or
    malformed; the message names the file and, where it applies, the line."""
