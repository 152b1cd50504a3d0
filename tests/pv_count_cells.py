# SPDX-License-Identifier: MIT
"""Points and cells of the last time step of an XDMF file, as ParaView's legacy reader
(XDMFReader) and its default one (Xdmf3ReaderS) load it: one line per reader,
"READER POINTS CELLS". Run with pvbatch (Debian: paraview, python3-paraview)."""
import sys

from paraview.simple import XDMFReader, Xdmf3ReaderS  # noqa: E402

path = sys.argv[1]
for name, make in (("XDMFReader", lambda: XDMFReader(FileNames=[path])),
                   ("Xdmf3ReaderS", lambda: Xdmf3ReaderS(FileName=[path]))):
    reader = make()
    times = list(reader.TimestepValues) if hasattr(reader.TimestepValues, "__len__") else []
    reader.UpdatePipeline(time=times[-1] if times else 0.0)
    info = reader.GetDataInformation()
    print(name, info.GetNumberOfPoints(), info.GetNumberOfCells(), flush=True)
