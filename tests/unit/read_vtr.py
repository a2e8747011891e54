"""Reads a .vtr file with VTK's own reader and prints what VTK sees, for test_output_writers.

Output, one item per line, numbers as Python repr (shortest round-trip text):
  dimensions NX NY NZ        (point dimensions)
  cells N
  bounds XMIN XMAX YMIN YMAX ZMIN ZMAX
  coords x|y|z V...
  time T                     (FieldData TIME)
  array NAME N V...          (every cell array, in file order, VTK cell order)
Exits non-zero if VTK reports any error, so a file VTK only half understands fails the test.
"""
import sys

from vtkmodules.vtkCommonCore import vtkCommand, vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOXML import vtkXMLRectilinearGridReader


def values(array):
    return [array.GetValue(k) for k in range(array.GetNumberOfTuples() * array.GetNumberOfComponents())]


def main(path):
    # Collect VTK's errors and warnings as text so they can fail the run, and report them once
    # (the logger would print each a second time).
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    window = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(window)

    errors = []
    reader = vtkXMLRectilinearGridReader()
    reader.AddObserver(vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    text = window.GetOutput()
    if errors or "ERROR" in text or grid is None or grid.GetNumberOfCells() == 0:
        sys.stderr.write("VTK could not read %s\n%s\n" % (path, text))
        return 1

    out = ["dimensions %d %d %d" % grid.GetDimensions(), "cells %d" % grid.GetNumberOfCells(),
           "bounds " + " ".join(repr(b) for b in grid.GetBounds())]
    for axis, coords in (("x", grid.GetXCoordinates()), ("y", grid.GetYCoordinates()),
                         ("z", grid.GetZCoordinates())):
        out.append("coords %s %s" % (axis, " ".join(repr(v) for v in values(coords))))
    time = grid.GetFieldData().GetArray("TIME")
    if time is None:
        sys.stderr.write("no TIME field data in %s\n" % path)
        return 1
    out.append("time %r" % time.GetValue(0))
    cells = grid.GetCellData()
    for k in range(cells.GetNumberOfArrays()):
        array = cells.GetArray(k)
        v = values(array)
        out.append("array %s %d %s" % (array.GetName(), len(v), " ".join(repr(x) for x in v)))
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write("usage: read_vtr.py FILE.vtr\n")
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
