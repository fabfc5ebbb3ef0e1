"""The configuration's schema: which keys exist, their types, and the ranges and choices some need.

The schema lives in two places that are one: ``conf/`` composed with no overrides defines every
key and its type (the type of its default value), and :data:`RULES` below adds what a default
cannot say (a range, a set of choices, ``null`` allowed, a number where the default is a whole
number). So a new key added to ``conf/`` with a default is checked at once, with its default's
type; it needs a line in :data:`RULES` only for a range or choices.

Types follow the default: ``true``/``false`` takes a boolean, a whole number an integer, a
decimal number any number, text a string, a list a list (its items of the type its default's
items share), a mapping the same keys, none missing and none added. A ``null`` default takes
anything unless a rule says more.

:func:`check` is what every stage's entry runs on the whole configuration before it touches a
file (``rsn.pipeline.cli.execute``), and what stage ``check_params`` runs first in ``dvc repro``,
before DVC removes any other stage's outputs.
"""

from __future__ import annotations

import difflib
import fnmatch
import functools
import json
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from rsn.pipeline.config import CONF_DIR

_KINDS = {
    "boolean": lambda v: isinstance(v, bool),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "number": lambda v: isinstance(v, int | float) and not isinstance(v, bool),
    "string": lambda v: isinstance(v, str),
    "list": lambda v: isinstance(v, list | tuple),
    "mapping": lambda v: isinstance(v, Mapping),
}
_ARTICLE = {"integer": "an integer", "list": "a list", "mapping": "a mapping"}
_PLURAL = {"boolean": "booleans", "mapping": "mappings"}


@dataclass(frozen=True)
class Rule:
    """What a key (or, for a list, each of its items) must be, beyond its default's type.

    Parameters
    ----------
    kind : str or None
        ``"integer"``, ``"number"``, ``"string"``, ``"boolean"``: replaces the type read off the
        default (``"number"`` for a key whose default is whole but whose meaning is not).
    low, high : float or None
        Bounds, inclusive unless `open_low` / `open_high`.
    choices : tuple
        The allowed values.
    pattern : str or None
        A regular expression a string value must match whole; `says` is what it means in words.
    nullable : bool
        ``null`` is allowed too.
    items : bool
        The value is a list and the rule applies to each item (for a key whose default is
        ``null``; a key whose default is a list always applies its rules to the items).
    """

    kind: str | None = None
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    open_high: bool = False
    choices: tuple[Any, ...] = ()
    pattern: str | None = None
    says: str = ""
    nullable: bool = False
    items: bool = False

    def allows(self, value: Any) -> bool:
        """Whether the scalar `value` lies in the range, among the choices, matches the pattern."""
        if self.choices and value not in self.choices:
            return False
        if self.pattern is not None:
            return isinstance(value, str) and re.fullmatch(self.pattern, value) is not None
        if self.low is not None and (value < self.low or (self.open_low and value == self.low)):
            return False
        return self.high is None or not (
            value > self.high or (self.open_high and value == self.high)
        )

    def describe(self) -> str:
        """The range and choices in words: ``>= 2``, ``in (0, 1)``, ``one of 'sim', 'logs'``."""
        if self.pattern is not None:
            return self.says
        if self.choices:
            return "one of " + ", ".join(repr(choice) for choice in self.choices)
        if self.low is not None and self.high is not None:
            left, right = "(" if self.open_low else "[", ")" if self.open_high else "]"
            return f"in {left}{_number(self.low)}, {_number(self.high)}{right}"
        if self.low is not None:
            return f"{'>' if self.open_low else '>='} {_number(self.low)}"
        if self.high is not None:
            return f"{'<' if self.open_high else '<='} {_number(self.high)}"
        return ""


def at_least(low: float, kind: str | None = None) -> Rule:
    """``>= low``."""
    return Rule(kind=kind, low=low)


def positive(kind: str | None = None) -> Rule:
    """``> 0``."""
    return Rule(kind=kind, low=0, open_low=True)


def between(low: float, high: float, *, open_ends: bool = False) -> Rule:
    """``[low, high]``, or ``(low, high)`` with `open_ends`."""
    return Rule(low=low, high=high, open_low=open_ends, open_high=open_ends)


def one_of(*choices: Any) -> Rule:
    """One of `choices`."""
    return Rule(choices=choices)


def matching(pattern: str, says: str) -> Rule:
    """A string matching the regular expression `pattern` whole; `says` it in words."""
    return Rule(kind="string", pattern=pattern, says=says)


def _profiles() -> tuple[str, ...]:
    return tuple(sorted(path.stem for path in (CONF_DIR / "profile").glob("*.yaml")))


# Ranges and choices, by dotted key; ``*`` matches any run of characters, dots included, so
# ``*.confidence`` is every key named ``confidence``. Every rule that matches a key applies.
RULES: dict[str, Rule] = {
    "seed": at_least(0),
    "jobs": at_least(1),
    "executor.backend": one_of("loky", "dask"),
    "executor.address": matching(
        r"local|(tcp|tls|ucx)://\S+", "'local' or a scheduler address such as tcp://host:8786"
    ),
    "profile.name": one_of(*_profiles()),
    "tracking.unreachable": one_of("fail", "local"),
    "paths.dataset_mirror": Rule(kind="string", nullable=True),
    "dataset.timeout_s": positive("number"),
    "augment.segmentation.originals": Rule(
        kind="integer", low=1, high=60, nullable=True, items=True
    ),
    "augment.recognition.originals_per_class": Rule(kind="integer", low=1, high=20, nullable=True),
    "augment.recognition.use": one_of("published", "regenerated"),
    "segmentation.folds": at_least(2),
    "*.inner_folds": at_least(2),
    "recognition.folds": at_least(2),
    "*.resamples": at_least(1),
    "*.confidence": between(0, 1, open_ends=True),
    "*_fraction": between(0, 1),
    "segmentation.codebook.covariance_type": one_of("full", "tied", "diag", "spherical"),
    "segmentation.codebook.components": at_least(1),
    "segmentation.patches.size": at_least(1),
    "segmentation.patches.per_class": at_least(1),
    "segmentation.codebook.fit_patches": Rule(kind="integer", low=1, nullable=True),
    "segmentation.baselines.frames_per_original": Rule(kind="integer", low=1, nullable=True),
    "grasp.source": one_of("sim", "logs"),
    "grasp.protocols": one_of("olg", "rg", "arg"),
    "grasp.tray.protocols": one_of("olg", "rg", "arg"),
    "grasp.trials_per_instrument": at_least(1),
    "grasp.tray.trays": at_least(1),
    "grasp.tray.attempts_per_instrument": positive("number"),
    # Physical quantities: a whole-number default (30 mm) does not make the key an integer.
    "grasp.*_mm": Rule(kind="number"),
    "grasp.*_mm_s": positive("number"),
    "grasp.*_mm_s2": positive("number"),
    "grasp.*_deg": Rule(kind="number"),
    "grasp.*_s": Rule(kind="number", low=0),
    "grasp.*_g": Rule(kind="number"),
    "grasp.camera.model": one_of("ideal", "kinect"),
    "grasp.control.olg_approach": one_of("guarded", "drive"),
    "grasp.rig.wrist_max_force": positive("number"),
    "grasp.rig.wrist_give_speed": positive("number"),
    "grasp.studies.sensitivity.protocols": one_of("olg", "rg"),
    "grasp.analysis.dose_resamples": at_least(1),
    "grasp.depth_model.scenes_per_kind": at_least(1),
    "grasp.depth_model.hull_grow_px": at_least(0),
    "grasp.depth_model.ks_patches_per_scene": at_least(1),
    "grasp.depth_model.ks_alpha": between(0, 1, open_ends=True),
    "grasp.depth_model.regions.*": at_least(1),
    "grasp.depth_model.measure.patch": at_least(4),
}


@functools.cache
def defaults() -> dict[str, Any]:
    """``conf/`` composed with no overrides and resolved: every key the schema knows."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from omegaconf import OmegaConf

    if GlobalHydra.instance().is_initialized():  # inside a Hydra app: its search path is conf/
        config = compose(config_name="config")
    else:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            config = compose(config_name="config")
    return OmegaConf.to_container(config, resolve=True)


def problems(config: Mapping[str, Any], schema: Mapping[str, Any] | None = None) -> list[str]:
    """Every way `config` breaks the schema, one line each: ``key=value: must be ...``.

    Parameters
    ----------
    config : mapping
        The whole resolved configuration.
    schema : mapping, optional
        The defaults that define the keys and types (:func:`defaults` when omitted).
    """
    found: list[str] = []
    _walk(config, defaults() if schema is None else schema, "", found)
    return found


def check(config: Mapping[str, Any], source: str = "params.yaml") -> None:
    """Raise on the first problem of `config` (see :func:`problems`).

    Raises
    ------
    ValueError
        One line: ``SOURCE: key=value: must be ...``, and how many more problems there are.
    """
    found = problems(config)
    if found:
        more = f" (and {len(found) - 1} more)" if len(found) > 1 else ""
        raise ValueError(f"{source}: {found[0]}{more}")


def _walk(value: Any, default: Any, key: str, found: list[str]) -> None:
    if isinstance(default, Mapping):
        if not isinstance(value, Mapping):
            found.append(f"{_show(key, value)}: must be a mapping of {_names(default)}")
            return
        for name in default:
            if name not in value:
                child = _join(key, name)
                found.append(
                    f"{child}: missing (renamed or deleted?); it {_expected(child, default[name])}"
                )
        for name in value:
            child = _join(key, name)
            if name not in default:
                near = difflib.get_close_matches(str(name), [str(n) for n in default], n=1)
                hint = (
                    f"did you mean {_join(key, near[0])}?"
                    if near
                    else f"allowed: {_names(default)}"
                )
                found.append(f"{_show(child, value[name])}: unknown key; {hint}")
            else:
                _walk(value[name], default[name], child, found)
        return
    problem = _leaf_problem(value, default, key)
    if problem:
        found.append(f"{_show(key, value)}: {problem}")


def _rules(key: str) -> list[Rule]:
    return [rule for pattern, rule in RULES.items() if fnmatch.fnmatchcase(key, pattern)]


def _kind(default: Any, rules: list[Rule]) -> str | None:
    """The type a value must have: a rule's `kind`, else its default's."""
    for rule in rules:
        if rule.kind:
            return rule.kind
    if default is None:
        return None
    return next(
        kind
        for kind in ("boolean", "integer", "number", "string", "list", "mapping")
        if _KINDS[kind](default)
    )


def _item_kind(default: list[Any], rules: list[Rule]) -> str | None:
    """The type of a list's items: a rule's `kind`, else the type its default's items share
    (``number`` for whole and decimal ones mixed)."""
    for rule in rules:
        if rule.kind:
            return rule.kind
    kinds = {_kind(item, []) for item in default}
    if kinds == {"integer", "number"}:
        return "number"
    return kinds.pop() if len(kinds) == 1 else None


def _is_list(default: Any, rules: list[Rule]) -> bool:
    return isinstance(default, list | tuple) or any(rule.items for rule in rules)


def _leaf_problem(value: Any, default: Any, key: str) -> str | None:
    rules = _rules(key)
    if value is None:
        allowed = default is None or any(rule.nullable for rule in rules)
        return None if allowed else _expected(key, default)
    if _is_list(default, rules):
        if not _KINDS["list"](value):
            return _expected(key, default)
        kind, items = _item_kind(default or [], rules), list(value)
    else:
        kind, items = _kind(default, rules), [value]
    for item in items:
        if kind and not _KINDS[kind](item):
            return _expected(key, default)
        checked = [rule for rule in rules if rule.choices or rule.pattern or _KINDS["number"](item)]
        if not all(rule.allows(item) for rule in checked):
            return _expected(key, default)
    return None


def _expected(key: str, default: Any) -> str:
    """``must be an integer >= 2``: the key's type and rules in words."""
    rules = _rules(key)
    limits = ", ".join(filter(None, (rule.describe() for rule in rules)))
    if _is_list(default, rules):
        kind = _item_kind(default or [], rules)
        words = f"a list of {_PLURAL.get(kind, f'{kind}s')}" if kind else "a list"
        words += f", each {limits}" if limits else ""
    elif any(rule.choices or rule.pattern for rule in rules):
        words = limits
    else:
        kind = _kind(default, rules)
        words = " ".join(filter(None, [_ARTICLE.get(kind, f"a {kind}") if kind else "", limits]))
    if any(rule.nullable for rule in rules):
        words += ", or null"
    return f"must be {words or 'any value'}"


def _join(prefix: str, name: Any) -> str:
    return f"{prefix}.{name}" if prefix else str(name)


def _show(key: str, value: Any) -> str:
    text = value if isinstance(value, str) else json.dumps(value, default=str)
    text = str(text)
    return f"{key}={text if len(text) <= 60 else text[:57] + '...'}"


def _names(mapping: Mapping[str, Any]) -> str:
    names = sorted(str(name) for name in mapping)
    return ", ".join(names[:8]) + (f" and {len(names) - 8} more" if len(names) > 8 else "")


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else str(value)
