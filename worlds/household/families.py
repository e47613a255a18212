"""Task families: what a goal asks for, as data (TTA* Sec. IV-A: "organizing tableware, cleaning
bedrooms, and preparing food"; LLM-MCTS / Watch-And-Help's put_fridge, put_dishwasher,
put_microwave, put_bathroom_cabinet, setup_table, prepare_wash, ...).

A family yields one goal predicate: move an object of one of its kinds to its target
(`relation` INSIDE or ON), or bring an appliance to a state. Simple tasks have one goal; hard
tasks combine two or more (TTA* "Simple tasks contain one goal, while hard tasks contain two or
more goals").
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Family:
    name: str
    relation: str               # INSIDE | ON | STATE
    target: str                 # furniture class
    kinds: tuple = ()           # object kinds it moves (catalog.LOCATION_PRIORS keys)
    state: str | None = None    # for relation STATE
    text: str = ""              # goal sentence template: {obj}, {target}


BASE_FAMILIES = (
    Family("put_fridge", "INSIDE", "fridge", ("cold_food", "fruit"), text="put the {obj} in the fridge"),
    Family("put_dishwasher", "INSIDE", "dishwasher", ("tableware",), text="put the {obj} in the dishwasher"),
    Family("put_microwave", "INSIDE", "microwave", ("cold_food",), text="put the {obj} in the microwave"),
    Family("organise_tableware", "INSIDE", "kitchen_cabinet", ("tableware",), text="put the {obj} away in the kitchen cabinet"),
    Family("setup_table", "ON", "kitchen_table", ("tableware",), text="put the {obj} on the kitchen table"),
    Family("clean_bedroom", "INSIDE", "closet", ("clothes",), text="put the {obj} in the closet"),
    Family("put_bathroom_cabinet", "INSIDE", "bathroom_cabinet", ("toiletry",), text="put the {obj} in the bathroom cabinet"),
    Family("prepare_snack", "ON", "coffee_table", ("dry_food", "fruit"), text="bring the {obj} to the coffee table"),
    Family("switch_on_tv", "STATE", "tv", state="ON", text="switch on the tv"),
)

NOVEL_FAMILIES = (
    Family("prepare_wash", "INSIDE", "washing_machine", ("clothes",), text="put the {obj} in the washing machine"),
    Family("store_books", "ON", "bookshelf", ("leisure",), text="put the {obj} on the bookshelf"),
    Family("prepare_food", "ON", "kitchen_counter", ("cold_food", "fruit"), text="put the {obj} on the kitchen counter"),
    Family("tidy_bathroom", "ON", "bathroom_counter", ("toiletry",), text="put the {obj} on the bathroom counter"),
    Family("switch_on_lamp", "STATE", "lamp", state="ON", text="switch on the lamp"),
)

FAMILIES = {f.name: f for f in BASE_FAMILIES + NOVEL_FAMILIES}
