"""Every option of an analysis in one place: its default, unit, meaning and text form.

:class:`Options` is the one place where a default lives. ``analyze()``'s keyword arguments, the
flags of every command (``inducedgait analyze --help``), the columns of a batch's settings file
and the "settings used" of a report all come from its fields (their ``metadata["option"]``,
an :class:`Option`); the tests check that they agree.

Choices are data: the contact model is a :class:`~inducedgait.core.contacts.ContactModel` from
:data:`~inducedgait.core.contacts.CONTACT_MODELS`, the other leg one of the types
:class:`OtherLeg`, :class:`OtherSide` and :class:`HalfCycle`. Text (a flag, a settings cell) is
turned into values by each option's ``parse``, which raises :class:`ValueError` with a message
that says what was expected.

The options live in the core so that every room takes its defaults from them: the core's own
functions (a filter's cutoff, an event's threshold), the readers (a gap limit, the leg to
read), ``analyze()`` and the command line. This module imports only the standard library and
the core's contact models and muscle sets, so that ``inducedgait --help`` starts at once.
"""

from __future__ import annotations

import math
import os
import textwrap
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from ..errors import InputError
from .contacts import CONTACT_MODELS, ContactModel
from .muscles import AUTO, Muscle

__all__ = [
    "BELT_SPEED_RANGE",
    "BODY_MASS_RANGE",
    "COMMANDS",
    "CONTACT_THRESHOLD_RANGE",
    "DEFAULTS",
    "FIGURE_FORMAT",
    "FIGURE_FORMATS",
    "INTERVALS",
    "JOINT_CENTRE_CHOICES",
    "KINEMATICS",
    "MIN_SAMPLES",
    "MODEL_KINDS",
    "NOT_APPLICABLE",
    "PROGRESSIONS",
    "SIDES",
    "Contralateral",
    "HalfCycle",
    "Option",
    "Options",
    "OtherLeg",
    "OtherSide",
    "checked_body_mass",
    "flag",
    "numpydoc_parameters",
    "option_fields",
    "whole_at_least",
]

#: The legs a C3D or TRC file can be read for.
SIDES = ("right", "left")
#: Where the joint points of a C3D or TRC file come from: the lab's own joint centres where the
#: file has them (Plug-in Gait's segment origins, ``RHJC`` …), or the markers alone.
JOINT_CENTRE_CHOICES = ("lab", "markers")
#: Lab axes along which the subject may walk.
PROGRESSIONS = ("+x", "-x", "+y", "-y")
#: The analysed interval by default: around the measured stances, or the whole trial.
INTERVALS = ("stances", "all")
#: Body models: the paper's one leg with HAT, or HAT and both legs.
MODEL_KINDS = ("one-leg", "bilateral")
#: The commands that analyse a trial (``demo`` takes no options).
COMMANDS = ("analyze", "validate", "inverse", "report", "batch")
#: A person's body mass, from a toddler to the heaviest gait patients. Units: kg.
BODY_MASS_RANGE = (5.0, 400.0)
#: A contact threshold beyond this would miss a walking foot's stance. Units: N.
CONTACT_THRESHOLD_RANGE = (0.0, 1000.0)
#: Treadmill belts run slower than this, either way. Units: m/s.
BELT_SPEED_RANGE = (-10.0, 10.0)
#: The fewest Monte Carlo samples that give a 90 % band (its edges are the 5 % and 95 % points).
MIN_SAMPLES = 20
#: The kinematics an analysis uses (issue 19): the rigid chain fitted to the points, or the
#: filtered points as measured.
KINEMATICS = ("rigid", "measured")
# Issue 20 item 8 (report time): the report's figure files, each figure drawn once per format.
#: What a report writes of each figure: a PNG (shown in the page), a vector SVG (shown in the
#: page instead), or both (the page shows the PNG).
FIGURE_FORMATS = ("png", "svg", "both")
#: The report's figure files by default: PNG only, each figure drawn once.
FIGURE_FORMAT = "png"


@dataclass(frozen=True, eq=False)
class OtherLeg:
    """The other leg's own trial (same frames): its hip load by inverse dynamics.

    Parameters
    ----------
    trial : str, path, pandas.DataFrame or Trial
        The other leg's trial table or file (its own points and force plate).

    Examples
    --------
    >>> OtherLeg("walk_left.csv").text
    'walk_left.csv'
    """

    trial: Any

    @property
    def text(self) -> str:
        """The trial as written on a command line (its source for an in-memory trial)."""
        if isinstance(self.trial, str | os.PathLike):
            return str(self.trial)
        return str(getattr(self.trial, "source", "<DataFrame>"))


@dataclass(frozen=True)
class OtherSide:
    """The other leg of the same C3D or TRC file.

    Examples
    --------
    >>> OtherSide().text
    'other-side'
    """

    text = "other-side"


@dataclass(frozen=True)
class HalfCycle:
    """The other leg's hip load estimated as this leg's own, half a gait cycle later.

    Examples
    --------
    >>> HalfCycle().text
    'half-cycle'
    """

    text = "half-cycle"


#: Where the other leg's hip load comes from.
Contralateral = OtherLeg | OtherSide | HalfCycle


@dataclass(frozen=True)
class Option:
    """What an option means and how it is written: the metadata of an :class:`Options` field.

    Parameters
    ----------
    help : str
        One sentence for ``--help`` and docstrings (without the default, which is added).
    group : str
        The heading it is listed under: ``"reading"`` (C3D and TRC files), ``"body"``,
        ``"signal"``, ``"interval"`` or ``"analysis"``.
    parse : callable
        Text -> value, raising :class:`ValueError` with what was expected.
    metavar : str, optional
        The value's placeholder on the command line, with its unit (``KG``, ``HZ|none``).
    unit : str, optional
        The value's unit, for the report and docs.
    path : bool, default False
        The value names a file (relative to a batch settings file, hashed by content).
    python_type : str
        The type as numpydoc writes it, without the default, e.g. ``"float or None"``.
    const : object, optional
        The value of the flag given without one (its value is then optional on the command
        line: ``--uncertainty`` or ``--uncertainty 200``).

    Examples
    --------
    >>> Options.option("cutoff").metavar
    'HZ|none'
    """

    help: str
    group: str
    parse: Callable[[str], Any]
    metavar: str | None = None
    unit: str | None = None
    path: bool = False
    python_type: str = "str"
    const: Any = None


def _number(kind: str, accept: Callable[[float], bool]) -> Callable[[str], float]:
    """A parser of a finite number that ``accept`` takes; ``kind`` says which, for messages."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except (TypeError, ValueError):
            raise ValueError(f"expected a number, got {text!r}") from None
        if not (math.isfinite(value) and accept(value)):
            raise ValueError(f"expected {kind}, got {text!r}")
        return value

    return parse


#: What static optimisation's exponent must be, and why (issue 21).
EXPONENT_KIND = (
    "a number > 1 (at p = 1 the cost Σ f/F_max is linear and its minimiser not unique in general)"
)
positive_mass = _number("a positive number of kg", lambda value: value > 0)
non_negative_force = _number("a number >= 0 N", lambda value: value >= 0)
time_point = _number("a finite number of s", lambda value: True)
speed = _number("a finite number of m/s", lambda value: True)


def parse_cutoff(text: str) -> float | None:
    """A low-pass cutoff in Hz, or ``none`` for no filtering.

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    float or None
        Units: Hz.

    Raises
    ------
    ValueError
        If it is neither ``none`` nor a positive number.

    Examples
    --------
    >>> parse_cutoff("6"), parse_cutoff("none")
    (6.0, None)
    """
    if text.strip().lower() == "none":
        return None
    return _number("a positive frequency in Hz or 'none'", lambda value: value > 0)(text)


def whole_at_least(minimum: int, what: str = "a whole number") -> Callable[[str], int]:
    """A parser of whole numbers of at least ``minimum``, for options and flags.

    Parameters
    ----------
    minimum : int
        The smallest number accepted.
    what : str, default "a whole number"
        What the number is, for the error message.

    Returns
    -------
    callable
        Text -> int, raising ValueError (``expected {what} >= {minimum}, got …``) on text that
        is not a whole number of at least ``minimum``.

    Examples
    --------
    >>> whole_at_least(1)("2")
    2
    >>> whole_at_least(1, "a number of workers")("0")
    Traceback (most recent call last):
    ...
    ValueError: expected a number of workers >= 1, got '0'
    """

    def parse(text: str) -> int:
        try:
            value = int(text)
        except (TypeError, ValueError):
            value = None
        if value is None or value < minimum:
            raise ValueError(f"expected {what} >= {minimum}, got {text!r}")
        return value

    parse.__name__ = f"whole_at_least_{minimum}"
    return parse


#: A whole number >= 0 (e.g. frames).
parse_whole = whole_at_least(0)
#: A number of Monte Carlo samples: at least 20, as a 90 % band needs.
parse_samples = whole_at_least(MIN_SAMPLES, "a whole number of samples")


def _choice(choices: tuple[str, ...]) -> Callable[[str], str]:
    """A parser of one of ``choices``."""
    kind = " or ".join(choices) if len(choices) == 2 else "one of " + ", ".join(choices)

    def parse(text: str) -> str:
        if text not in choices:
            raise ValueError(f"expected {kind}, got {text!r}")
        return text

    return parse


def parse_contact(text: str) -> ContactModel:
    """A contact model by name (:data:`~inducedgait.core.contacts.CONTACT_MODELS`).

    Parameters
    ----------
    text : str
        Its name.

    Returns
    -------
    ContactModel

    Raises
    ------
    ValueError
        If no contact model has that name.

    Examples
    --------
    >>> parse_contact("weld").weld
    True
    """
    if text not in CONTACT_MODELS:
        raise ValueError(f"unknown contact model {text!r}; choose {', '.join(CONTACT_MODELS)}")
    return CONTACT_MODELS[text]


def parse_contralateral(text: str) -> Contralateral:
    """``other-side``, ``half-cycle`` or the other leg's trial file.

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    OtherSide, HalfCycle or OtherLeg

    Examples
    --------
    >>> parse_contralateral("half-cycle"), parse_contralateral("left.csv").trial
    (HalfCycle(), 'left.csv')
    """
    for mode in (OtherSide(), HalfCycle()):
        if text == mode.text:
            return mode
    return OtherLeg(text)


def parse_muscles(text: str) -> str:
    """A built-in muscle set's name, ``auto``, a TOML file (kept as text) or ``none``.

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    str or None

    Examples
    --------
    >>> parse_muscles("soleus-gastrocnemius"), parse_muscles("none")
    ('soleus-gastrocnemius', None)
    """
    return None if text.strip().lower() == "none" else text


def _flag(text: str) -> bool:
    value = text.strip().lower()
    if value in ("1", "true", "yes"):
        return True
    if value in ("0", "false", "no", ""):
        return False
    raise ValueError(f"expected true or false, got {text!r}")


def _text(text: str) -> str:
    return text


def _meta(**option: Any) -> dict[str, Option]:
    """A field's metadata: its :class:`Option`."""
    return {"option": Option(**option)}


#: Why an option does not apply to a command: ``(command, option) -> reason``.
NOT_APPLICABLE: dict[tuple[str, str], str] = {
    **{
        ("inverse", name): "inverse dynamics uses the measured ground reaction at the CoP of one "
        "leg and computes no induced accelerations or powers"
        for name in (
            "contact",
            "contralateral",
            "model_kind",
            "muscles",
            "reserve_moment",
            "activation_exponent",
            "per_unit",
            "belt_speed",
            "uncertainty",
            "seed",
        )
    },
    ("validate", "per_unit"): "the checks compare the sources' sum with the measured force and "
    "power, which potentials per unit of moment or force do not add up to",
    **{
        ("validate", name): "the checks compare the point analysis with the measured force and "
        "power; bands of the checks themselves are not computed"
        for name in ("uncertainty", "seed")
    },
}


@dataclass(frozen=True)
class Options:
    """The options of an analysis (DESIGN §2), validated; the one place of every default.

    Parameters
    ----------
    {parameters}

    Raises
    ------
    InputError
        If a value is of the wrong kind or out of range, or both ``model`` and ``body_mass``
        are given.

    Examples
    --------
    >>> options = Options(body_mass=70.0, contact="weld")
    >>> options.cutoff, options.contact.name
    (6.0, 'weld')
    >>> Options(contact_threshold=-1)
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: contact threshold must be >= 0 N, got -1
    """

    side: str = field(
        default="right",
        metadata=_meta(
            help="the leg to read from a C3D or TRC file",
            group="reading",
            parse=_choice(SIDES),
            metavar="right|left",
            python_type='{"right", "left"}',
        ),
    )
    marker_map: Any = field(
        default=None,
        metadata=_meta(
            help='a TOML file naming the markers of each point ([right] mtp = "R_TOE" …); '
            "default: the common marker sets' names (Plug-in Gait, Helen Hayes, Motion "
            "Analysis, CAST), read as side + landmark",
            group="reading",
            parse=_text,
            metavar="MAP.toml",
            path=True,
            python_type="str, path-like or mapping",
        ),
    )
    joint_centres: str = field(
        default="lab",
        metadata=_meta(
            help="the joint points of a C3D or TRC file: 'lab', the lab's own joint centres "
            "where the file has them (Plug-in Gait's RFEP, RFEO, RTIO, RFOO; RHJC, RKJC, RAJC), "
            "else the markers; 'markers', the markers alone (the hip from the pelvis markers)",
            group="reading",
            parse=_choice(JOINT_CENTRE_CHOICES),
            metavar="|".join(JOINT_CENTRE_CHOICES),
            python_type='{"lab", "markers"}',
        ),
    )
    forces: Any = field(
        default=None,
        metadata=_meta(
            help="the ground reaction forces of a .trc trial: the OpenSim .mot file recorded "
            "with it (a .c3d file holds its own force plates); default: none",
            group="reading",
            parse=_text,
            metavar="GRF.mot",
            path=True,
            python_type="str or path-like",
        ),
    )
    max_gap: int = field(
        default=10,
        metadata=_meta(
            help="longest gap of a point (a marker of a C3D or TRC file, a point column of a "
            "CSV table) filled by cubic spline; longer ones, and gaps at the edges, are trimmed "
            "off",
            group="reading",
            parse=parse_whole,
            metavar="FRAMES",
            unit="frames",
            python_type="int",
        ),
    )
    progression: str | None = field(
        default=None,
        metadata=_meta(
            help="the lab axis along which the subject walks in a C3D or TRC file "
            "(+x, -x, +y or -y); default: detected",
            group="reading",
            parse=_choice(PROGRESSIONS),
            metavar="AXIS",
            python_type='{"+x", "-x", "+y", "-y"}',
        ),
    )
    model: Any = field(
        default=None,
        metadata=_meta(
            help="the segment parameters: a TOML file with [segments.foot], [segments.shank], "
            "[segments.thigh], [segments.hat] (mass in kg, com as a fraction, inertia in "
            "kg m²); default: none, give this or --body-mass",
            group="body",
            parse=_text,
            metavar="MODEL.toml",
            path=True,
            python_type="str, path-like or Model",
        ),
    )
    body_mass: float | None = field(
        default=None,
        metadata=_meta(
            help="or: the body mass, scaling Winter's (2009) table to the trial's segment "
            "lengths; default: none, give this or --model",
            group="body",
            parse=positive_mass,
            metavar="KG",
            unit="kg",
            python_type="float",
        ),
    )
    # Issue 18 item 3 (estimate): a static trial that weighs the subject.
    static: Any = field(
        default=None,
        metadata=_meta(
            help="a static trial (C3D or TRC) of the subject standing on force plates: their "
            "mean vertical force while still, / g, is the body mass where neither --model, "
            "--body-mass nor the file gives one; default: none (the walking trial's own plates "
            "weigh the subject where they can)",
            group="body",
            parse=_text,
            metavar="STATIC.c3d",
            path=True,
            python_type="str or path-like",
        ),
    )
    # Issue 18 item 4 (estimate): the analysed interval, chosen around the measured stances.
    interval: str = field(
        default="stances",
        metadata=_meta(
            help="the frames analysed and judged where --start and --end are not given: "
            "'stances', the stances that a force plate measures with the swing before and after "
            "each (the rest of the trial, e.g. a turn at the walkway's end, is left out and the "
            "notes say so); 'all', the whole trial",
            group="interval",
            parse=_choice(INTERVALS),
            metavar="|".join(INTERVALS),
            python_type='{"stances", "all"}',
        ),
    )
    cutoff: float | None = field(
        default=6.0,
        metadata=_meta(
            help="low-pass cutoff of the 4th-order zero-lag Butterworth filter of the points; "
            "'none': the points as given",
            group="signal",
            parse=parse_cutoff,
            metavar="HZ|none",
            unit="Hz",
            python_type="float or None",
        ),
    )
    contact_threshold: float = field(
        default=20.0,
        metadata=_meta(
            help="vertical ground reaction force above which a foot has ground contact",
            group="signal",
            parse=non_negative_force,
            metavar="N",
            unit="N",
            python_type="float",
        ),
    )
    filter_forces: bool = field(
        default=False,
        metadata=_meta(
            help="low-pass the ground reaction and the CoP with the points' filter, stance by "
            "stance (the moment about the CoP kept), as the points are; default: as measured "
            "(the paper's)",
            group="signal",
            parse=_flag,
            python_type="bool",
        ),
    )
    start: float | None = field(
        default=None,
        metadata=_meta(
            help="analyse from this time on; default: the first frame",
            group="interval",
            parse=time_point,
            metavar="S",
            unit="s",
            python_type="float",
        ),
    )
    end: float | None = field(
        default=None,
        metadata=_meta(
            help="analyse up to this time; default: the last frame",
            group="interval",
            parse=time_point,
            metavar="S",
            unit="s",
            python_type="float",
        ),
    )
    contact: Any = field(
        default="cop",
        metadata=_meta(
            help="the foot-ground contact in stance: "
            + "; ".join(f"{name} = {model.description}" for name, model in CONTACT_MODELS.items()),
            group="analysis",
            parse=parse_contact,
            metavar="|".join(CONTACT_MODELS),
            python_type="ContactModel or str",
        ),
    )
    contralateral: Any = field(
        default=None,
        metadata=_meta(
            help="the other leg: its trial table (the same rate and clock; its hip force and "
            "moment become the source 'contralateral'); 'other-side': the other leg of the same "
            "C3D or TRC file; 'half-cycle': this leg's own, half a gait cycle later; default: "
            "none, no other leg (the HAT then lacks its load throughout: its push in double "
            "support, all of its support while this leg swings)",
            group="analysis",
            parse=parse_contralateral,
            metavar="OTHER.csv|other-side|half-cycle",
            path=True,
            python_type="OtherLeg, OtherSide, HalfCycle, str, path or DataFrame",
        ),
    )
    model_kind: str = field(
        default="one-leg",
        metadata=_meta(
            help="one-leg (the paper's) or bilateral: HAT and both legs, the other leg from "
            "--contralateral",
            group="analysis",
            parse=_choice(MODEL_KINDS),
            metavar="|".join(MODEL_KINDS),
            python_type='{"one-leg", "bilateral"}',
        ),
    )
    muscles: Any = field(
        default=AUTO,
        metadata=_meta(
            help="muscles as sources: a built-in set, 'soleus-gastrocnemius' (the paper's "
            "example: each takes half the ankle moment) or 'lower-limb' (the nine sagittal "
            "muscles of OpenSim's gait10dof18musc, shared by static optimisation), a TOML file "
            "with [muscles.*] tables, or 'none'; default: 'auto', the paper's soleus and "
            "gastrocnemius wherever the ankle moment is known",
            group="analysis",
            parse=parse_muscles,
            metavar="NAME|FILE.toml",
            path=True,
            python_type="str, path or tuple of Muscle",
        ),
    )
    per_unit: bool = field(
        default=False,
        metadata=_meta(
            help="each joint-moment source per N m and each muscle per N of force (the sources' "
            "potential; no total); default: off, the measured moments and forces",
            group="analysis",
            parse=_flag,
            python_type="bool",
        ),
    )
    belt_speed: float | None = field(
        default=None,
        metadata=_meta(
            help="treadmill belt speed, + backwards (the way a belt carries the foot), for the "
            "powers in the belt's frame; 0: over ground, the lab frame; default: detected "
            "from the stance foot",
            group="analysis",
            parse=speed,
            metavar="M/S",
            unit="m/s",
            python_type="float",
        ),
    )
    repair_spikes: bool = field(
        default=False,
        metadata=_meta(
            help="replace isolated spikes (1-3 frames off a point by over 5 cm or a force by "
            "over 500 N) by straight lines between their neighbours; default: off, they are only "
            "reported, with a warning",
            group="signal",
            parse=_flag,
            python_type="bool",
        ),
    )
    allow_implausible: bool = field(
        default=False,
        metadata=_meta(
            help="analyse a trial or model that fails a plausibility check (sampling rate, "
            "direction, units, segment lengths and masses, GRF against body weight, CoP off "
            "the foot, gravity), with a warning in every output; default: off, such input is "
            "refused",
            group="analysis",
            parse=_flag,
            python_type="bool",
        ),
    )

    uncertainty: int | None = field(
        default=None,
        metadata=_meta(
            help="uncertainty bands: analyse N versions of the inputs, each perturbed by its "
            "assumed errors (segment parameters, CoP, joint centres and skin movement, filter "
            "cutoff, contact threshold, moment arms), and add their 5 %, 50 % and 95 % points "
            "(q05, q50, q95) to every table, a sensitivity table and the other contact models' "
            "curves; default: none, no bands",
            group="analysis",
            parse=parse_samples,
            metavar="N",
            python_type="int",
            const=1000,
        ),
    )
    seed: int = field(
        default=0,
        metadata=_meta(
            help="seed of the random versions of --uncertainty: the same seed, the same bands",
            group="analysis",
            parse=parse_whole,
            metavar="SEED",
            python_type="int",
        ),
    )
    # Issue 19: the kinematics the rigid model can hold.
    kinematics: str = field(
        default="rigid",
        metadata=_meta(
            help="rigid: the chain of rigid segments (each its median filtered length) fitted "
            "to the filtered points frame by frame by weighted least squares, the feet's points "
            "weighing most, so that the joints hold for positions, velocities and "
            "accelerations; measured: the filtered points as they are (segments change length)",
            group="signal",
            parse=_choice(KINEMATICS),
            metavar="|".join(KINEMATICS),
            python_type='{"rigid", "measured"}',
        ),
    )
    # Issue 21 (every major muscle): static optimisation's reserve actuators.
    reserve_moment: float = field(
        default=1.0,
        metadata=_meta(
            help="static optimisation of --muscles lower-limb: the reserve moment per joint "
            "(an ideal actuator for what the muscles cannot make) that costs as much as a fully "
            "active muscle (OpenSim's reserve actuators have an optimal force of 1 N m)",
            group="analysis",
            parse=_number("a positive moment in N m", lambda value: value > 0),
            metavar="NM",
            unit="N m",
            python_type="float",
        ),
    )
    # Issue 21 (every major muscle): static optimisation's cost exponent.
    activation_exponent: float = field(
        default=2.0,
        metadata=_meta(
            help="static optimisation of --muscles lower-limb: p of the muscles' cost "
            "Σ (f/F_max)^p (OpenSim's activation exponent), any p > 1 (at p = 1 the cost is "
            "linear and its minimiser not unique in general)",
            group="analysis",
            parse=_number(EXPONENT_KIND, lambda value: value > 1),
            metavar="P",
            unit="1",
            python_type="float",
        ),
    )

    def __post_init__(self) -> None:
        if self.model is not None and self.body_mass is not None:
            raise InputError("give a model or a body mass, not both")
        if self.body_mass is not None:
            checked_body_mass(self.body_mass)
        if self.static is not None and not isinstance(self.static, str | os.PathLike):
            raise InputError(f"static must be a C3D or TRC file, got {self.static!r}")
        if self.interval not in INTERVALS:
            raise InputError(
                f"interval must be one of {', '.join(INTERVALS)}, got {self.interval!r}"
            )
        # The cutoff's range depends on the trial's sampling rate: checked with the trial.
        for name in ("contact threshold", "cutoff"):
            value = getattr(self, name.replace(" ", "_"))
            if value is not None and not _is_number(value, lambda v: True):
                raise InputError(f"{name} must be a number, got {value!r}")
        if self.contact_threshold < 0:
            raise InputError(f"contact threshold must be >= 0 N, got {self.contact_threshold}")
        if self.contact_threshold > CONTACT_THRESHOLD_RANGE[1]:
            raise InputError(
                f"contact threshold must be at most {CONTACT_THRESHOLD_RANGE[1]:g} N (a walking "
                f"foot's stance carries hundreds of N), got {self.contact_threshold:g} N"
            )
        for name in ("start", "end"):
            value = getattr(self, name)
            if value is not None and not _is_number(value, lambda v: True):
                raise InputError(f"{name} must be a number of s, got {value!r}")
        if self.belt_speed is not None and not _is_number(self.belt_speed, lambda v: True):
            raise InputError(f"belt speed must be a number of m/s, got {self.belt_speed!r}")
        if self.belt_speed is not None and not (
            BELT_SPEED_RANGE[0] <= self.belt_speed <= BELT_SPEED_RANGE[1]
        ):
            raise InputError(
                f"belt speed must be within {BELT_SPEED_RANGE[0]:g} … {BELT_SPEED_RANGE[1]:g} m/s "
                f"(a treadmill's), got {self.belt_speed:g} m/s"
            )
        if self.side not in SIDES:
            raise InputError(f"side must be one of {', '.join(SIDES)}, got {self.side!r}")
        if self.joint_centres not in JOINT_CENTRE_CHOICES:
            raise InputError(
                f"joint centres must be one of {', '.join(JOINT_CENTRE_CHOICES)}, got "
                f"{self.joint_centres!r}"
            )
        if self.progression is not None and self.progression not in PROGRESSIONS:
            raise InputError(
                f"progression must be one of {', '.join(PROGRESSIONS)}, got {self.progression!r}"
            )
        if isinstance(self.max_gap, bool) or not isinstance(self.max_gap, int) or self.max_gap < 0:
            raise InputError(f"max gap must be a whole number of frames >= 0, got {self.max_gap!r}")
        if self.model_kind not in MODEL_KINDS:
            raise InputError(
                f"unknown model kind {self.model_kind!r}; choose {', '.join(MODEL_KINDS)}"
            )
        for name in ("per_unit", "filter_forces", "repair_spikes", "allow_implausible"):
            if not isinstance(getattr(self, name), bool):
                text = name.replace("_", " ")
                raise InputError(f"{text} must be True or False, got {getattr(self, name)!r}")
        samples = self.uncertainty
        if samples is not None and (
            isinstance(samples, bool) or not isinstance(samples, int) or samples < MIN_SAMPLES
        ):
            raise InputError(
                f"uncertainty must be a whole number of samples >= {MIN_SAMPLES}, got {samples!r}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"seed must be a whole number >= 0, got {self.seed!r}")
        if self.kinematics not in KINEMATICS:
            raise InputError(
                f"kinematics must be one of {', '.join(KINEMATICS)}, got {self.kinematics!r}"
            )
        if isinstance(self.contact, str):
            if self.contact not in CONTACT_MODELS:
                raise InputError(
                    f"unknown contact model {self.contact!r}; choose {', '.join(CONTACT_MODELS)}"
                )
            object.__setattr__(self, "contact", CONTACT_MODELS[self.contact])
        elif not isinstance(self.contact, ContactModel):
            raise InputError(f"contact must be a contact model's name, got {self.contact!r}")
        other = self.contralateral
        if isinstance(other, str):
            object.__setattr__(self, "contralateral", parse_contralateral(other))
        elif other is not None and not isinstance(other, OtherLeg | OtherSide | HalfCycle):
            object.__setattr__(self, "contralateral", OtherLeg(other))
        reserve = self.reserve_moment
        if isinstance(reserve, bool) or not (
            isinstance(reserve, int | float) and math.isfinite(reserve) and reserve > 0
        ):
            raise InputError(f"reserve moment must be > 0 N m, got {reserve!r}")
        exponent = self.activation_exponent
        if isinstance(exponent, bool) or not (
            isinstance(exponent, int | float) and math.isfinite(exponent) and exponent > 1
        ):
            raise InputError(f"activation exponent must be {EXPONENT_KIND}, got {exponent!r}")
        muscles = self.muscles
        if muscles is not None and not isinstance(muscles, str | os.PathLike | tuple):
            raise InputError(
                f"muscles must be a set's name, a file or Muscle objects, got {muscles!r}"
            )
        if isinstance(muscles, tuple) and not all(isinstance(m, Muscle) for m in muscles):
            raise InputError("muscles given as a tuple must all be Muscle objects")

    @classmethod
    def option(cls, name: str) -> Option:
        """The metadata of one option.

        Parameters
        ----------
        name : str
            The field's name.

        Returns
        -------
        Option

        Examples
        --------
        >>> Options.option("body_mass").unit
        'kg'
        """
        return next(f for f in fields(cls) if f.name == name).metadata["option"]

    @classmethod
    def from_text(cls, values: Mapping[str, str], **given: Any) -> Options:
        """Options from text (a settings file's cells), each parsed by its option.

        Parameters
        ----------
        values : mapping of str to str
            Option name -> text; empty text leaves the default.
        **given
            Values already parsed (they win over ``values``).

        Returns
        -------
        Options

        Raises
        ------
        InputError
            If a name is not an option, or a text cannot be parsed (naming the option).

        Examples
        --------
        >>> Options.from_text({"cutoff": "none", "contact": "mtp"}).contact.name
        'mtp'
        """
        parsed = {}
        known = {f.name for f in fields(cls)}
        for name, text in values.items():
            if name not in known:
                raise InputError(f"unknown option {name!r}; known: {', '.join(sorted(known))}")
            if text is None or str(text).strip() == "":
                continue
            try:
                parsed[name] = cls.option(name).parse(str(text))
            except ValueError as error:
                raise InputError(f"{name}: {error}", key=name) from None
        return cls(**{**parsed, **given})

    def as_text(self) -> dict[str, str]:
        """Every option as text, as a command line or a settings file would write it.

        Returns
        -------
        dict of str to str
            Option name -> text; empty for an option left unset (None).

        Examples
        --------
        >>> Options(body_mass=70.0, cutoff=None).as_text()["cutoff"]
        'none'
        """
        text = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("cutoff", "muscles") and value is None:
                text[f.name] = "none"
            elif value is None:
                text[f.name] = ""
            elif isinstance(value, ContactModel):
                text[f.name] = value.name
            elif isinstance(value, OtherLeg | OtherSide | HalfCycle):
                text[f.name] = value.text
            elif isinstance(value, tuple):
                text[f.name] = ",".join(muscle.name for muscle in value)
            elif f.name == "model" and not isinstance(value, str | os.PathLike):
                text[f.name] = "(a Model object)"
            elif isinstance(value, bool):
                text[f.name] = "true" if value else "false"
            elif isinstance(value, float | int):
                text[f.name] = f"{value:g}"
            else:
                text[f.name] = str(getattr(value, "source", value))
        return text

    @property
    def reading(self) -> dict[str, Any]:
        """The options that a C3D or TRC reader takes.

        Examples
        --------
        >>> sorted(Options().reading)  # doctest: +NORMALIZE_WHITESPACE
        ['contact_threshold', 'end', 'forces', 'joint_centres', 'marker_map', 'max_gap',
         'progression', 'side', 'start']
        """
        names = [f.name for f in fields(self) if f.metadata["option"].group == "reading"]
        return {name: getattr(self, name) for name in (*names, "contact_threshold", "start", "end")}


def numpydoc_parameters(names: list[str] | None = None, *, indent: str = "    ") -> str:
    """The numpydoc ``Parameters`` entries of options, from their metadata and defaults.

    Parameters
    ----------
    names : list of str, optional
        The options, in this order; None: all.
    indent : str, default "    "
        Prefix of every line after the first.

    Returns
    -------
    str
        ``name : type, default value`` (or ``, optional``) and the help, with its unit.

    Examples
    --------
    >>> print(numpydoc_parameters(["contact_threshold"], indent=""))
    contact_threshold : float, default 20.0
        Vertical ground reaction force above which a foot has ground contact. Units: N.
    """
    entries = []
    for f in fields(Options):
        if names is not None and f.name not in names:
            continue
        option = f.metadata["option"]
        kind = (
            f"{option.python_type}, optional"
            if f.default is None
            else (f"{option.python_type}, default {f.default!r}")
        )
        text = option.help[0].upper() + option.help[1:] + "."
        if option.unit:
            text += f" Units: {option.unit}."
        lines = textwrap.wrap(text, width=96 - len(indent), break_on_hyphens=False)
        entries.append(f"{f.name} : {kind}\n" + "\n".join(indent + "    " + line for line in lines))
    order = {name: i for i, name in enumerate(names or [])}
    if names is not None:
        entries.sort(key=lambda entry: order[entry.split(" : ")[0]])
    return ("\n" + indent).join(entries)


def checked_body_mass(value: Any) -> float:
    """A body mass, checked: a positive finite number, a person's.

    Parameters
    ----------
    value : float
        Units: kg.

    Returns
    -------
    float
        Units: kg.

    Raises
    ------
    InputError
        If it is not a positive finite number, or lies outside a person's 5–400 kg.

    Examples
    --------
    >>> checked_body_mass(70)
    70.0
    >>> checked_body_mass(1e9)
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: body mass must be within 5–400 kg (a person's), got 1e+09 kg
    """
    if not _is_number(value, lambda v: v > 0):
        raise InputError(f"body mass must be a positive number of kg, got {value!r}")
    low, high = BODY_MASS_RANGE
    if not low <= value <= high:
        hint = " (in g?)" if low <= value / 1000 <= high else ""
        raise InputError(
            f"body mass must be within {low:g}–{high:g} kg (a person's), got {value:g} kg{hint}"
        )
    return float(value)


def flag(name: str) -> str:
    """The command-line flag of an option: ``body_mass`` -> ``--body-mass``.

    Parameters
    ----------
    name : str
        The option's name.

    Returns
    -------
    str
        ``--`` and the name with hyphens.

    Examples
    --------
    >>> flag("contact_threshold")
    '--contact-threshold'
    """
    return "--" + name.replace("_", "-")


def _is_number(value: Any, accept: Callable[[float], bool]) -> bool:
    return (
        not isinstance(value, bool)
        and isinstance(value, int | float)
        and math.isfinite(value)
        and accept(value)
    )


def option_fields(command: str | None = None) -> list[Any]:
    """The fields of :class:`Options` that a command takes, in their order.

    Parameters
    ----------
    command : str, optional
        One of :data:`COMMANDS`; None: all fields.

    Returns
    -------
    list of dataclasses.Field
        Each with its :class:`Option` in ``metadata["option"]``.

    Examples
    --------
    >>> [f.name for f in option_fields("inverse")][-5:]
    ['start', 'end', 'repair_spikes', 'allow_implausible', 'kinematics']
    >>> NOT_APPLICABLE["validate", "per_unit"][:40]
    "the checks compare the sources' sum with"
    """
    return [f for f in fields(Options) if (command, f.name) not in NOT_APPLICABLE]


Options.__doc__ = Options.__doc__.replace("{parameters}", numpydoc_parameters())

#: Every default, as one object (``DEFAULTS.cutoff`` is 6.0).
DEFAULTS = Options()
