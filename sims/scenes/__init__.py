"""The registry of scenes, by name. Each scene is built from seeded parameters:

    params = entry.sample_params(rng)          # np.random.Generator: what varies per seed
    scene = entry.build(params, gui=False)     # owns a Station; scene.station.close() ends it
    skill = scene.skill(name, theta)           # one of scene.skill_names, with policy Θ
    skill = scene.skill(name)                  # ... with the skill's own defaults (recoveries)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sims.scenes import egg_spatula, insertion, lid_pan


@dataclass(frozen=True)
class SceneEntry:
    name: str
    description: str
    sample_params: Callable[[np.random.Generator], object]
    build: Callable[..., Any]  # the scene: a station, skills and its ground truth
    skill_names: tuple[str, ...]
    objects: tuple[str, ...]
    first_skill: tuple[str, object]  # the scene's operation and its default Θ, for demos and benches
    regions: dict[str, tuple[str, tuple[int, ...] | None]]  # region name -> (object, links; None: all)
    truths: tuple[str, ...]  # names of the scene's ground-truth predicates (evaluation only)
    deformable: tuple[str, ...] = ()  # objects whose region perception cuts anew (graph cuts)
    contracts: dict = field(default_factory=dict)  # skill name -> skills.contract.SkillContract
    held_at_start: tuple[str, ...] = ()  # what the hands hold at t = 0


SCENES: dict[str, SceneEntry] = {
    entry.name: entry for entry in (
        SceneEntry("egg_spatula", "serve a fried egg from a pan onto a dish with a spatula (Op.5, 4, 3, 6)",
                   egg_spatula.sample_params, egg_spatula.EggSpatulaScene,
                   egg_spatula.EggSpatulaScene.skill_names, ("spatula", "egg", "pan", "dish"), ("scoop", 0.0),
                   {"spatula": ("spatula", None), "spatula.blade": ("spatula", (-1,)),
                    "egg": ("egg", None), "pan": ("pan", None), "dish": ("dish", None)},
                   ("egg_on_spatula", "egg_on_dish", "egg_dropped"), deformable=("egg",),
                   contracts=egg_spatula.EggSpatulaScene.contracts, held_at_start=("spatula", "pan")),
        SceneEntry("file_folder", "put a file into a folder held in the other hand (Op.7)",
                   insertion.sample_params, insertion.FileFolderScene,
                   insertion.FileFolderScene.skill_names, ("file", "folder"), ("insert", -6.0),
                   {"file": ("file", None), "folder": ("folder", None)}, ("inside",),
                   contracts=insertion.FileFolderScene.skill_contracts(), held_at_start=("file", "folder")),
        SceneEntry("sleeve_card", "slide a sleeve over a card held in the other hand (Op.8)",
                   insertion.sample_params, insertion.SleeveCardScene,
                   insertion.SleeveCardScene.skill_names, ("sleeve", "card"), ("insert", -6.0),
                   {"sleeve": ("sleeve", None), "card": ("card", None)}, ("inside",),
                   contracts=insertion.SleeveCardScene.skill_contracts(), held_at_start=("sleeve", "card")),
        SceneEntry("lid_on_pan", "put a lid on a pot (Op.1)",
                   lambda rng: lid_pan.sample_params(rng, lid_on_pot=False), lid_pan.LidPanScene,
                   lid_pan.LidPanScene.skill_names, ("lid", "pot"), ("place_lid", (0.0, 0.0)),
                   {"lid": ("lid", None), "pot": ("pot", None), "table": ("table", None)}, ("lid_seated", "lid_off"),
                   contracts=lid_pan.LidPanScene.contracts, held_at_start=("lid",)),
        SceneEntry("lid_off_pan", "take a lid off a pot and set it aside (Op.2)",
                   lambda rng: lid_pan.sample_params(rng, lid_on_pot=True), lid_pan.LidPanScene,
                   lid_pan.LidPanScene.skill_names, ("lid", "pot"), ("take_lid_off", (0.0, 0.0)),
                   {"lid": ("lid", None), "pot": ("pot", None), "table": ("table", None)}, ("lid_seated", "lid_off"),
                   contracts=lid_pan.LidPanScene.contracts),
    )
}
