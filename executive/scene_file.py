"""Scene files (``format: contact-executive/scene/1``) → skills.scene.SceneSpec.

Read without a simulator: part kinds and their fields come from the world backend's catalogue
(``WorldBackend.part_kinds``, no physics loaded), skills from the skill library. Every mistake
is a TaskFileError at its line and column naming the valid choices; ``load_scene`` reports
every error it finds in one pass (up to MAX_ERRORS_PER_FILE), each top-level section and each
object, skill and truth checked on its own.

A task names its scene by a path relative to the task file (``scene: book_on_tray.yaml``) or,
for the shipped ones, by name (``scene: lid_on_pan``). README's "Writing a scene" shows a file.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from executive.errors import ErrorCollector, TaskFileError, choices_hint
from executive.yaml_fields import Keys, check_format, choice, kind_of, mapping, number, string
from executive.yaml_source import Located, load_located
from skills.library import LibrarySkill
from skills.scene import (
    DRAW_KINDS,
    PREDICATE_KINDS,
    ArmSetup,
    CameraSetup,
    Draw,
    GripSpec,
    ObjectSpec,
    PartKind,
    PhysicsSetup,
    PoseSpec,
    Predicate,
    SceneSpec,
    SkillBinding,
    Value,
    nominal,
    references,
)

SCENE_FORMAT = "contact-executive/scene/1"
HANDS = ("left", "right")
SCENE_KEYS = Keys(("format", "scene", "description", "objects", "regions", "skills", "truths"),
                  ("physics", "camera", "arms", "draws", "places", "deformable", "settle_s"))
PHYSICS_KEYS = Keys((), ("physics_rate_hz", "control_rate_hz", "solver_iterations"))
CAMERA_KEYS = Keys((), ("width_px", "height_px", "fov_vertical_deg", "eye_m", "target_m", "up_world"))
ARM_KEYS = Keys((), ("mount_m", "yaw_deg", "grip_force_n"))
OBJECT_KEYS = ("part", "pose", "held", "surface", "texture", "link_rgba")  # and the part's own fields
POSE_KEYS = Keys((), ("position_m", "offset_m", "rpy_deg", "pivot_m", "relative_to"))
GRIP_KEYS = Keys(("hand",), ("anchor", "position_m", "rpy_deg", "offset_m", "along_m"))
SURFACE_KEYS = ("lateral_friction", "spinning_friction", "rolling_friction", "restitution")
SURFACE_NAMES = {"lateral_friction": "lateral", "spinning_friction": "spinning", "rolling_friction": "rolling",
                 "restitution": "restitution"}
REGION_KEYS = Keys(("object",), ("links",))
RESERVED_OBJECTS = ("table",)  # the station's own


def load_scene(path: str | Path, part_kinds: Mapping[str, PartKind], skills: Mapping[str, LibrarySkill]) -> SceneSpec:
    path = Path(path)
    node = load_located(path)
    root = mapping(node, "a scene", SCENE_KEYS)
    errors = ErrorCollector()
    errors.attempt(check_format, root, SCENE_FORMAT)
    name = errors.attempt(string, root["scene"], "scene")
    description = errors.attempt(string, root["description"], "description")
    physics = errors.attempt(_physics, root["physics"]) if "physics" in root else PhysicsSetup()
    camera = errors.attempt(_camera, root["camera"]) if "camera" in root else CameraSetup()
    draws = errors.attempt(_draws, root["draws"]) if "draws" in root else ()
    draw_names = {draw.name: draw for draw in draws or ()}
    arms = errors.attempt(_arms, root["arms"], draw_names) if "arms" in root else {}
    objects = _objects(root["objects"], path, part_kinds, draw_names, errors)
    object_names = tuple(spec.name for spec in objects)
    places = errors.attempt(_places, root["places"], object_names) if "places" in root else {}
    known_places = tuple(places or {}) + tuple(spec.name for spec in objects
                                               if nominal(spec.pose.position_m) is not None)
    regions = errors.attempt(_regions, root["regions"], object_names + RESERVED_OBJECTS)
    deformable = errors.attempt(_names, root["deformable"], "deformable object", object_names) \
        if "deformable" in root else ()
    bindings = _skills(root["skills"], skills, object_names, known_places, errors)
    truths = _truths(root["truths"], object_names + RESERVED_OBJECTS, errors)
    settle_s = errors.attempt(number, root["settle_s"], "settle_s", 0.0, 10.0) if "settle_s" in root else 0.25
    errors.raise_any()
    scene_skills = {binding.name: (binding.skill, binding.params[skills[binding.skill].moves])
                    for binding in bindings}
    contracts = {binding.name: skills[binding.skill].contract(binding.name, binding.params, scene_skills)
                 for binding in bindings}
    assert name is not None and description is not None and physics is not None and camera is not None
    assert regions is not None and arms is not None and places is not None and deformable is not None
    return SceneSpec(name=name, description=description, path=path.resolve(), physics=physics, camera=camera,
                     arms=arms, draws=tuple(draws or ()), objects=tuple(objects), places=places, regions=regions,
                     deformable=tuple(deformable), skills={binding.name: binding for binding in bindings},
                     contracts=contracts, truths=truths, settle_s=float(settle_s or 0.25))


# --- values --------------------------------------------------------------------------------

def _value(node: Located, what: str, draws: Mapping[str, Draw], size: int | None = None,
           sizes: tuple[int, ...] | None = None) -> Value:
    """A number, a draw's name ($name), or a list of those (``size`` or one of ``sizes`` long)."""
    value = node.value
    if isinstance(value, str):
        if not value.startswith("$") or value[1:] not in draws:
            raise node.error(f"{what} must be a number or a draw's name ($name), got {value!r}"
                             f"{choices_hint(value.lstrip('$'), ['$' + n for n in draws])}")
        return value
    if isinstance(value, list):
        allowed = sizes if sizes is not None else ((size,) if size is not None else None)
        if allowed is not None and len(value) not in allowed:
            raise node.error(f"{what} takes {' or '.join(map(str, allowed))} values, got {len(value)}")
        return tuple(_value(entry, f"{what}[{index}]", draws) for index, entry in enumerate(value))
    if size is not None and size > 1:
        raise node.error(f"{what} takes a list of {size} values, got {kind_of(value)}")
    return float(number(node, what))


def _triple(node: Located, what: str) -> tuple[float, float, float]:
    values = node.value
    if not isinstance(values, list) or len(values) != 3:
        raise node.error(f"{what} takes a list of 3 numbers, got {kind_of(values)}")
    x, y, z = (float(number(entry, what)) for entry in values)
    return (x, y, z)


# --- sections --------------------------------------------------------------------------------

def _physics(node: Located) -> PhysicsSetup:
    """Rates rather than periods, so that 1/240 s is exact: physics_rate_hz steps a second,
    control_rate_hz control periods a second (the physics rate a whole multiple of it)."""
    fields = mapping(node, "physics", PHYSICS_KEYS)
    default = PhysicsSetup()
    physics_hz = number(fields["physics_rate_hz"], "physics_rate_hz", 20, 10_000, integer=True) \
        if "physics_rate_hz" in fields else round(1 / default.time_step_s)
    control_hz = number(fields["control_rate_hz"], "control_rate_hz", 10, 1_000, integer=True) \
        if "control_rate_hz" in fields else round(1 / default.control_period_s)
    if physics_hz % control_hz:
        raise node.error(f"physics_rate_hz ({physics_hz}) must be a whole multiple of control_rate_hz ({control_hz})")
    iterations = number(fields["solver_iterations"], "solver_iterations", 1, 1000, integer=True) \
        if "solver_iterations" in fields else default.solver_iterations
    return PhysicsSetup(1.0 / physics_hz, 1.0 / control_hz, int(iterations))


def _camera(node: Located) -> CameraSetup:
    fields = mapping(node, "camera", CAMERA_KEYS)
    default = CameraSetup()
    return CameraSetup(
        width_px=int(number(fields["width_px"], "width_px", 16, 4096, integer=True)) if "width_px" in fields
        else default.width_px,
        height_px=int(number(fields["height_px"], "height_px", 16, 4096, integer=True)) if "height_px" in fields
        else default.height_px,
        fov_vertical_deg=float(number(fields["fov_vertical_deg"], "fov_vertical_deg", 5.0, 150.0))
        if "fov_vertical_deg" in fields else default.fov_vertical_deg,
        eye_m=_triple(fields["eye_m"], "eye_m") if "eye_m" in fields else default.eye_m,
        target_m=_triple(fields["target_m"], "target_m") if "target_m" in fields else default.target_m,
        up_world=_triple(fields["up_world"], "up_world") if "up_world" in fields else default.up_world)


def _draws(node: Located) -> tuple[Draw, ...]:
    if not isinstance(node.value, dict):
        raise node.error(f"draws must be a mapping of names to draws, got {kind_of(node.value)}")
    draws = []
    for name, body in node.value.items():
        fields = body.value if isinstance(body.value, dict) else None
        if fields is None or len(fields) != 1:
            raise body.error(f"draw {name!r} is a mapping with one of{choices_hint('', DRAW_KINDS)[7:]}, "
                             f"e.g. {{uniform: [0.1, 0.2]}}")
        (kind, args), = fields.items()
        if kind not in DRAW_KINDS:
            raise body.key_error(kind, f"unknown draw kind {kind!r}{choices_hint(kind, DRAW_KINDS)}")
        draws.append(_draw(name, kind, args))
    return tuple(draws)


def _draw(name: str, kind: str, args: Located) -> Draw:
    if kind == "choice":
        if not isinstance(args.value, list) or not args.value:
            raise args.error(f"choice takes a non-empty list of numbers, got {kind_of(args.value)}")
        return Draw(name, kind, choices=tuple(float(number(entry, f"{name} choice")) for entry in args.value))
    if kind == "uniform" and isinstance(args.value, dict):
        fields = mapping(args, f"draw {name!r}", Keys(("low", "high")))
        lows, highs = (fields[key].value for key in ("low", "high"))
        if not isinstance(lows, list) or not isinstance(highs, list) or len(lows) != len(highs) or not lows:
            raise args.error("uniform's low and high must be lists of the same length")
        low = tuple(float(number(entry, f"{name}.low")) for entry in lows)
        high = tuple(float(number(entry, f"{name}.high")) for entry in highs)
    else:
        if not isinstance(args.value, list) or len(args.value) != 2:
            raise args.error(f"{kind} takes [low, high], got {kind_of(args.value)}")
        low = (float(number(args.value[0], f"{name} bound")),)
        high = (float(number(args.value[1], f"{name} bound")),)
    if any(lo > hi for lo, hi in zip(low, high)):
        raise args.error(f"draw {name!r}: low must not exceed high")
    if kind == "polar" and low[0] < 0:
        raise args.error(f"polar distances are not negative, got {low[0]}")
    return Draw(name, kind, low=low, high=high)


def _arms(node: Located, draws: Mapping[str, Draw]) -> dict[str, ArmSetup]:
    arms = {}
    for hand, body in mapping(node, "arms", (), HANDS).items():
        fields = mapping(body, f"arm {hand!r}", ARM_KEYS)
        mount = None
        if "mount_m" in fields or "yaw_deg" in fields:
            if "mount_m" not in fields or "yaw_deg" not in fields:
                raise body.error(f"arm {hand!r}: mount_m and yaw_deg go together")
            mount_node = fields["mount_m"]
            if not isinstance(mount_node.value, list) or len(mount_node.value) != 2:
                raise mount_node.error("mount_m takes [x, y] [m]")
            x, y = (float(number(entry, "mount_m", -2.0, 2.0)) for entry in mount_node.value)
            mount = (x, y, float(number(fields["yaw_deg"], "yaw_deg", -360, 360)))
        grip = _value(fields["grip_force_n"], "grip_force_n", draws) if "grip_force_n" in fields else None
        arms[hand] = ArmSetup(mount, grip)
    return arms


def _objects(node: Located, path: Path, part_kinds: Mapping[str, PartKind], draws: Mapping[str, Draw],
             errors: ErrorCollector) -> list[ObjectSpec]:
    if not isinstance(node.value, dict) or not node.value:
        errors.attempt(_raise, node.error(f"objects must be a mapping of names to objects, got {kind_of(node.value)}"))
        return []
    objects: list[ObjectSpec] = []
    for name, body in node.value.items():
        if name in RESERVED_OBJECTS:
            errors.attempt(_raise, node.key_error(name, f"{name!r} is the station's own object; name it otherwise"))
            continue
        spec = errors.attempt(_object, name, body, path, part_kinds, draws, [o.name for o in objects])
        if spec is not None:
            objects.append(spec)
    return objects


def _raise(error: TaskFileError) -> None:
    raise error


def _object(name: str, node: Located, path: Path, part_kinds: Mapping[str, PartKind], draws: Mapping[str, Draw],
            earlier: list[str]) -> ObjectSpec:
    if not isinstance(node.value, dict) or "part" not in node.value:
        raise node.error(f"object {name!r} needs a 'part'{choices_hint('', part_kinds)}")
    kind = part_kinds[choice(node.value["part"], "part", part_kinds)]
    fields = mapping(node, f"object {name!r} ({kind.name})", ("part",), OBJECT_KEYS[1:] + tuple(kind.fields))
    values: dict[str, Value] = {}
    for field_name, default in kind.fields.items():
        if field_name not in fields:
            continue
        field_node, what = fields[field_name], f"{name}.{field_name}"
        if field_name in kind.files:
            file = path.parent / string(field_node, what)
            if not file.is_file():
                raise field_node.error(f"{what}: no such file {file} (paths are relative to the scene file)")
            values[field_name] = field_node.value
        elif isinstance(default, bool):
            if not isinstance(field_node.value, bool):
                raise field_node.error(f"{what} must be true or false, got {kind_of(field_node.value)}")
            values[field_name] = 1.0 if field_node.value else 0.0
        elif isinstance(default, tuple):
            values[field_name] = _value(field_node, what, draws, size=len(default))
        elif isinstance(default, int) and not isinstance(default, float):
            values[field_name] = float(number(field_node, what, 1, 10_000, integer=True))
        else:
            values[field_name] = _value(field_node, what, draws)
    pose = _pose(fields["pose"], name, draws, earlier) if "pose" in fields else PoseSpec()
    held = _grip(fields["held"], name, kind, draws) if "held" in fields else None
    surface = {}
    if "surface" in fields:
        for key, value in mapping(fields["surface"], f"{name}.surface", (), SURFACE_KEYS).items():
            surface[SURFACE_NAMES[key]] = _value(value, f"{name}.surface.{key}", draws)
    texture = None
    if "texture" in fields:
        texture = path.parent / string(fields["texture"], f"{name}.texture")
        if not texture.is_file():
            raise fields["texture"].error(f"{name}.texture: no such file {texture} (relative to the scene file)")
        texture = texture.resolve()
    link_rgba = _link_colours(fields["link_rgba"], name) if "link_rgba" in fields else ()
    return ObjectSpec(name, kind.name, values, pose, held, surface, texture, link_rgba)


def _link_colours(node: Located, name: str) -> tuple[tuple[float, float, float, float] | None, ...]:
    """``link_rgba: [BASE, LINK0, …]``, each an RGBA in [0, 1] or null (the link's own)."""
    if not isinstance(node.value, list) or not node.value:
        raise node.error(f"{name}.link_rgba must be a list of colours, the base's first (null keeps a link's own)")
    colours: list[tuple[float, float, float, float] | None] = []
    for index, item in enumerate(node.value):
        if item.value is None:
            colours.append(None)
            continue
        if not isinstance(item.value, list) or len(item.value) != 4:
            raise item.error(f"{name}.link_rgba[{index}] must be an RGBA: four numbers in [0, 1], or null")
        red, green, blue, alpha = (float(number(part, f"{name}.link_rgba[{index}]", 0.0, 1.0)) for part in item.value)
        colours.append((red, green, blue, alpha))
    return tuple(colours)


def _pose(node: Located, name: str, draws: Mapping[str, Draw], earlier: list[str]) -> PoseSpec:
    fields = mapping(node, f"{name}.pose", POSE_KEYS)
    relative_to = None
    if "relative_to" in fields:
        relative_to = string(fields["relative_to"], f"{name}.pose.relative_to")
        if relative_to not in earlier:
            raise fields["relative_to"].error(f"{name}.pose.relative_to names an object listed before it"
                                              f"{choices_hint(relative_to, earlier)}")
    return PoseSpec(
        position_m=_value(fields["position_m"], f"{name}.pose.position_m", draws, size=3)
        if "position_m" in fields else (0.0, 0.0, 0.0),
        offset_m=_value(fields["offset_m"], f"{name}.pose.offset_m", draws, sizes=(2, 3))
        if "offset_m" in fields else None,
        rpy_deg=_value(fields["rpy_deg"], f"{name}.pose.rpy_deg", draws, size=3)
        if "rpy_deg" in fields else (0.0, 0.0, 0.0),
        pivot_m=_triple(fields["pivot_m"], f"{name}.pose.pivot_m") if "pivot_m" in fields else (0.0, 0.0, 0.0),
        relative_to=relative_to)


def _grip(node: Located, name: str, kind: PartKind, draws: Mapping[str, Draw]) -> GripSpec:
    fields = mapping(node, f"{name}.held", GRIP_KEYS)
    hand = choice(fields["hand"], "hand", HANDS)
    anchor = choice(fields["anchor"], f"anchor of a {kind.name}", kind.anchors) if "anchor" in fields else None
    known = {}
    for key in ("position_m", "rpy_deg"):  # the robot's belief: declared, never drawn
        if key in fields:
            value = _value(fields[key], f"{name}.held.{key}", draws, size=3)
            if references(value):
                raise fields[key].error(f"{name}.held.{key} is what the robot believes of its grip and cannot be "
                                        f"drawn; put the drawn part in offset_m")
            known[key] = value
    offset = _value(fields["offset_m"], f"{name}.held.offset_m", draws, sizes=(2, 3)) if "offset_m" in fields else None
    along = None
    if "along_m" in fields:
        if anchor is None:
            raise fields["along_m"].error(f"{name}.held.along_m slides the grip along an anchor: give held.anchor"
                                          f"{choices_hint('', kind.anchors)}")
        along = _value(fields["along_m"], f"{name}.held.along_m", draws)
    return GripSpec(hand=hand, anchor=anchor, offset_m=offset, along_m=along, declared_at=(node.line, node.column),
                    **known)


def _places(node: Located, objects: tuple[str, ...]) -> dict[str, tuple[float, float, float]]:
    if not isinstance(node.value, dict):
        raise node.error(f"places must be a mapping, got {kind_of(node.value)}")
    places = {}
    for name, value in node.value.items():
        if name in objects:
            raise node.key_error(name, f"place {name!r} is an object's name: an object's declared position "
                                       f"is a place already")
        places[name] = _triple(value, f"place {name}")
    return places


def _regions(node: Located, objects: tuple[str, ...]) -> dict[str, tuple[str, tuple[int, ...] | None]]:
    if not isinstance(node.value, dict) or not node.value:
        raise node.error(f"regions must be a mapping of region names to objects, got {kind_of(node.value)}")
    regions: dict[str, tuple[str, tuple[int, ...] | None]] = {}
    for name, body in node.value.items():
        if isinstance(body.value, str):
            regions[name] = (choice(body, f"object of region {name!r}", objects), None)
            continue
        fields = mapping(body, f"region {name!r}", REGION_KEYS)
        obj = choice(fields["object"], f"object of region {name!r}", objects)
        links = None
        if "links" in fields:
            links_node = fields["links"]
            if not isinstance(links_node.value, list) or not links_node.value:
                raise links_node.error("links takes a list of link indices (−1: the base)")
            links = tuple(int(number(entry, "link", -1, 1000, integer=True)) for entry in links_node.value)
        regions[name] = (obj, links)
    return regions


def _names(node: Located, what: str, choices: tuple[str, ...]) -> tuple[str, ...]:
    if not isinstance(node.value, list):
        raise node.error(f"a list of {what}s, got {kind_of(node.value)}")
    return tuple(choice(entry, what, choices) for entry in node.value)


def _skills(node: Located, library: Mapping[str, LibrarySkill], objects: tuple[str, ...],
            places: tuple[str, ...], errors: ErrorCollector) -> list[SkillBinding]:
    if not isinstance(node.value, dict) or not node.value:
        errors.attempt(_raise, node.error(f"skills must be a mapping of names to library skills, got "
                                          f"{kind_of(node.value)}"))
        return []
    bindings = []
    for name, body in node.value.items():
        binding = errors.attempt(_binding, name, body, library, objects, places)
        if binding is not None:
            bindings.append(binding)
    return bindings


def _binding(name: str, node: Located, library: Mapping[str, LibrarySkill], objects: tuple[str, ...],
             places: tuple[str, ...]) -> SkillBinding:
    if not isinstance(node.value, dict) or "skill" not in node.value:
        raise node.error(f"skill {name!r} needs 'skill', one of the library's{choices_hint('', library)}")
    entry = library[choice(node.value["skill"], "library skill", library)]
    names = tuple(param.name for param in entry.params)
    fields = mapping(node, f"skill {name!r} ({entry.name})", ("skill",), names)
    missing = [param.name for param in entry.params if param.default is None and param.name not in fields]
    if missing:
        raise node.error(f"skill {name!r} ({entry.name}) is missing {', '.join(missing)} "
                         f"(its parameters: {', '.join(names)})")
    params: dict[str, Any] = {}
    for param in entry.params:
        if param.name not in fields:
            continue
        value_node, what = fields[param.name], f"{name}.{param.name}"
        if param.kind == "hand":
            params[param.name] = choice(value_node, what, HANDS)
        elif param.kind == "object":
            params[param.name] = choice(value_node, what, objects)
        elif param.kind == "place":
            params[param.name] = choice(value_node, f"{what} (a place)", places)
        elif param.kind == "vector":
            if not isinstance(value_node.value, list):
                raise value_node.error(f"{what} takes a list of numbers, got {kind_of(value_node.value)}")
            params[param.name] = tuple(float(number(entry, what)) for entry in value_node.value)
        else:
            params[param.name] = float(number(value_node, what))
    return SkillBinding(name, entry.name, params)


def _truths(node: Located, objects: tuple[str, ...], errors: ErrorCollector) -> dict[str, Predicate]:
    if not isinstance(node.value, dict) or not node.value:
        errors.attempt(_raise, node.error(f"truths must be a mapping of names to predicates, got "
                                          f"{kind_of(node.value)}"))
        return {}
    truths = {}
    for name, body in node.value.items():
        predicate = errors.attempt(_predicate, body, objects)
        if predicate is not None:
            truths[name] = predicate
    return truths


def _predicate(node: Located, objects: tuple[str, ...]) -> Predicate:
    """{all: [...]}, {any: [...]}, {not: P}, {contact: [a, b]}, {centred: [a, b], within_m: 0.006},
    {upright: a, within_deg: 3}, ... (skills.scene.PREDICATE_KINDS)."""
    if not isinstance(node.value, dict):
        raise node.error(f"a predicate is a mapping with one of{choices_hint('', PREDICATE_KINDS)[7:]}")
    kinds = [key for key in node.value if key in PREDICATE_KINDS]
    if len(kinds) != 1:
        raise node.error(f"a predicate names one kind{choices_hint('', PREDICATE_KINDS)}")
    kind = kinds[0]
    count, threshold = PREDICATE_KINDS[kind]
    fields = mapping(node, f"predicate {kind!r}", (kind,) + ((threshold,) if threshold else ()))
    body = fields[kind]
    if kind in ("all", "any"):
        if not isinstance(body.value, list) or not body.value:
            raise body.error(f"{kind} takes a non-empty list of predicates")
        return Predicate(kind, parts=tuple(_predicate(part, objects) for part in body.value))
    if kind == "not":
        return Predicate(kind, parts=(_predicate(body, objects),))
    entries = body.value if isinstance(body.value, list) else [body]
    if len(entries) != count:
        raise body.error(f"{kind} is about {count} object{'s' if count > 1 else ''}, got {len(entries)}")
    names = tuple(choice(entry, f"object of {kind}", objects) for entry in entries)
    return Predicate(kind, names, float(number(fields[threshold], threshold)) if threshold else 0.0)
