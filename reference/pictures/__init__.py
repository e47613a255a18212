"""Pictures for people, as SVG and HTML written with the standard library (docs/index.md, "Pictures").

    svg.py     the primitives: a canvas, text widths, the palette
    tree.py    the executed task tree (SVG), and its ASCII and Graphviz DOT forms
    scene.py   a labelled top-down tabletop or kitchen scene
    charts.py  the benchmarks' bar and line charts
    viewer.py  the episode viewer: one self-contained HTML page stepping through a TTA* or DAHLIA run
               (viewer_tta.py and viewer_dahlia.py read the traces; viewer_paper.py quotes the papers)
"""
