"""The figures of sm7sim, drawn with matplotlib from the data files sm7sim writes beside them.

Each figure F has its data in F_data.csv beside it: one row per plotted point or bar, the columns
named with their units, numbers exact (a missing value is empty). The function of the same name in
sm7_figures.figures draws it:

    tracks          Figs 5-7, tracks.png of run and of each paper condition
    fig8_region_A   Fig 8, the paper's region A
    fig9_region_B   Fig 9, the paper's region B
    summary         a dataset's summary.png

sm7sim runs this package after writing the data (one process for all of a command's figures), and
`sm7sim plot DIR` redraws a folder's. By hand, with Debian's python3-matplotlib and python3-numpy:

    PYTHONPATH=python /usr/bin/python3 -m sm7_figures --formats png,pdf out/paper

Restyling: sm7.mplstyle beside this file is the figures' style (fonts, sizes, colours, grid); set
SM7_FIGURE_STYLE to matplotlib style names or .mplstyle files (comma-separated) to apply on top of
it, or edit the functions in figures.py.
"""
