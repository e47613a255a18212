"""Apartment layouts: which rooms an apartment has and the furniture in each (data).

Base apartments furnish the Base, Novel Object and Novel Task splits and the training split;
the unseen apartments (other room sets, duplicated and relocated furniture, furniture classes the
base apartments lack) furnish Novel Scene and Novel Composition (TTA* Sec. IV-A "novel
environments"). VirtualHome room classes are used: kitchen, livingroom, bedroom, bathroom,
dining_room, home_office.
"""

from __future__ import annotations

# name -> ((room class, (furniture classes...)), ...)
BASE_APARTMENTS = {
    "apartment_a": (
        ("kitchen", ("fridge", "dishwasher", "microwave", "kitchen_cabinet", "kitchen_cabinet",
                     "kitchen_counter", "kitchen_table", "stove", "sink")),
        ("livingroom", ("sofa", "coffee_table", "tv", "bookshelf", "lamp")),
        ("bedroom", ("bed", "nightstand", "closet", "dresser")),
        ("bathroom", ("bathroom_cabinet", "bathroom_counter", "washing_machine", "toilet", "sink")),
    ),
    "apartment_b": (
        ("kitchen", ("fridge", "dishwasher", "microwave", "kitchen_cabinet", "kitchen_counter",
                     "kitchen_counter", "kitchen_table", "stove", "sink", "coffee_maker")),
        ("livingroom", ("sofa", "coffee_table", "tv", "bookshelf", "desk", "lamp")),
        ("bedroom", ("bed", "nightstand", "nightstand", "closet")),
        ("bathroom", ("bathroom_cabinet", "bathroom_counter", "washing_machine", "toilet")),
    ),
    "apartment_c": (
        ("kitchen", ("fridge", "dishwasher", "microwave", "kitchen_cabinet", "kitchen_cabinet",
                     "kitchen_cabinet", "kitchen_counter", "stove", "sink")),
        ("dining_room", ("kitchen_table", "coffee_table")),
        ("livingroom", ("sofa", "tv", "bookshelf", "lamp")),
        ("bedroom", ("bed", "closet", "dresser", "nightstand")),
        ("bathroom", ("bathroom_cabinet", "washing_machine", "toilet", "sink")),
    ),
    "apartment_d": (
        ("kitchen", ("fridge", "dishwasher", "microwave", "kitchen_cabinet", "kitchen_counter",
                     "kitchen_table", "stove", "sink")),
        ("livingroom", ("sofa", "coffee_table", "tv", "bookshelf", "desk", "lamp")),
        ("bedroom", ("bed", "nightstand", "closet", "dresser")),
        ("bathroom", ("bathroom_cabinet", "bathroom_counter", "washing_machine", "toilet", "sink")),
        ("home_office", ("desk", "bookshelf", "lamp")),
    ),
}

UNSEEN_APARTMENTS = {
    "apartment_x": (
        ("kitchen", ("fridge", "microwave", "cupboard", "cupboard", "kitchen_counter", "stove", "sink",
                     "dishwasher", "kitchen_cabinet")),
        ("dining_room", ("kitchen_table", "side_table")),
        ("livingroom", ("sofa", "coffee_table", "tv", "shelf", "lamp", "bookshelf")),
        ("bedroom", ("bed", "wardrobe", "nightstand", "closet")),
        ("bathroom", ("bathroom_cabinet", "shelf", "washing_machine", "toilet", "bathroom_counter")),
    ),
    "apartment_y": (
        ("kitchen", ("fridge", "dishwasher", "kitchen_cabinet", "kitchen_counter", "kitchen_table",
                     "stove", "sink", "cupboard")),
        ("livingroom", ("sofa", "sofa", "coffee_table", "tv", "side_table", "bookshelf", "microwave")),
        ("bedroom", ("bed", "wardrobe", "dresser", "lamp", "closet")),
        ("bathroom", ("bathroom_cabinet", "washing_machine", "toilet", "sink", "bathroom_counter")),
    ),
    "apartment_z": (
        ("kitchen", ("fridge", "fridge", "dishwasher", "microwave", "kitchen_cabinet", "cupboard",
                     "kitchen_counter", "stove")),
        ("dining_room", ("kitchen_table", "shelf", "lamp")),
        ("livingroom", ("sofa", "coffee_table", "tv", "bookshelf", "side_table")),
        ("bedroom", ("bed", "wardrobe", "nightstand", "closet")),
        ("home_office", ("desk", "shelf", "lamp")),
        ("bathroom", ("bathroom_cabinet", "bathroom_counter", "washing_machine", "toilet", "sink")),
    ),
}

ALL_APARTMENTS = {**BASE_APARTMENTS, **UNSEEN_APARTMENTS}
