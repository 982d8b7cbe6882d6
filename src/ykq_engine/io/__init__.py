"""What the engine reads and writes: case files (``casefile``, TOML), the workbooks (``workbook``
of a sweep with its sheets ``workbook_inputs`` and ``workbook_s_curve``, ``workbook_study`` of a
study, on the cells, styles and saving of ``workbook_cells``), atomic writes (``atomic``) and user
text made safe for terminals and spreadsheets (``safe_text``). docs/files.md. The workbook
modules import openpyxl, so this package imports none of its modules itself."""
