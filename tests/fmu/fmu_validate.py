"""fmu_validate.py FMU: fmpy's validation of an FMU (the XML schema, ModelStructure, start values, units, ...)
finds no problem, and every variable has a description and every Real variable a unit of UnitDefinitions."""
import sys
import zipfile
import xml.etree.ElementTree as ET

from fmpy.validation import validate_fmu

fmu = sys.argv[1]
problems = list(validate_fmu(fmu))
with zipfile.ZipFile(fmu) as z:
    names = set(z.namelist())
    root = ET.fromstring(z.read("modelDescription.xml"))
identifier = root.find("CoSimulation").get("modelIdentifier")
if f"binaries/linux64/{identifier}.so" not in names:
    problems.append(f"binaries/linux64/{identifier}.so is not in the FMU ({sorted(names)})")
units = {u.get("name") for u in root.iter("Unit")}
variables = root.find("ModelVariables").findall("ScalarVariable")
for v in variables:
    name = v.get("name")
    if not v.get("description"):
        problems.append(f"variable {name} has no description")
    real = v.find("Real")
    if real is not None and real.get("unit") not in units:
        problems.append(f"Real variable {name} has no unit of UnitDefinitions (unit = {real.get('unit')})")
for p in problems:
    print("problem:", p)
print(f"{fmu}: {len(variables)} variables, {len(problems)} problems")
sys.exit(1 if problems or not variables else 0)
