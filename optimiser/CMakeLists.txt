# optimiser: see README.md in this folder.
