#!/usr/bin/env python3
"""Fills translations/rovis_de.ts after lupdate: qualifies the contexts with the namespace that
tr() uses at run time (lupdate 6.4 drops C++17 nested namespaces: "BookList" instead of
"rovis::ui::BookList") and writes the German text of every source string from the table below.
Run by scripts/update_translations.sh; a source string missing here fails the run."""
import re
import sys
import xml.etree.ElementTree as ET

DE = {
    "Book": "Buch",
    "X [mm]": "X [mm]",
    "Y [mm]": "Y [mm]",
    "Z [mm]": "Z [mm]",
    "Psi [deg]": "Psi [Grad]",
    "Confidence": "Konfidenz",
    "No book selected. N: next book, P: previous book, Space: scanning mode.":
        "Kein Buch ausgewählt. N: nächstes Buch, P: vorheriges Buch, Leertaste: Abtastmodus.",
    "Book %1 at (%2, %3, %4) mm, Psi %5 deg. Enter: fetch it, Esc: cancel.":
        "Buch %1 bei (%2, %3, %4) mm, Psi %5 Grad. Eingabe: holen, Esc: abbrechen.",
    "Book %1 at (%2, %3, %4) mm, Psi %5 deg, lies under another book, which the arm must move first. Enter: fetch it, Esc: cancel.":
        "Buch %1 bei (%2, %3, %4) mm, Psi %5 Grad, liegt unter einem anderen Buch, das der Arm zuerst wegnehmen muss. Eingabe: holen, Esc: abbrechen.",
    "Fetch this book": "Dieses Buch holen",
    "Previous book": "Vorheriges Buch",
    "Next book": "Nächstes Buch",
    "Cancel": "Abbrechen",
    "Scanning mode": "Abtastmodus",
    "marker %1": "Marker %1",
    "cover part": "Teil eines Einbands",
    "Book %1": "Buch %1",
    "Thresholds set on the surface: T_H = %1, T_HG = %2":
        "Schwellen auf der Fläche gesetzt: T_H = %1, T_HG = %2",
    "Scanning mode on: press Space to fetch the highlighted book":
        "Abtastmodus an: Leertaste holt das hervorgehobene Buch",
    "Scanning mode off": "Abtastmodus aus",
    "Fetch request sent to the arm: book %1 at (%2, %3, %4) mm, Psi %5 deg":
        "Auftrag an den Arm gesendet: Buch %1 bei (%2, %3, %4) mm, Psi %5 Grad",
    "Selection cancelled": "Auswahl abgebrochen",
    "No book selected: press N for the next book":
        "Kein Buch ausgewählt: N wählt das nächste Buch",
    "Live view: %1 fps, results: %2 fps": "Livebild: %1 B/s, Ergebnisse: %2 B/s",
    "Processing: %1 ms": "Verarbeitung: %1 ms",
    "Dropped frames: %1": "Verworfene Bilder: %1",
    "Marker: in view": "Marker: sichtbar",
    "Marker: searching": "Marker: wird gesucht",
    "Marker: not in view, desk measured in stereo": "Marker: nicht sichtbar, Tisch aus Stereo vermessen",
    "Marker: not in view": "Marker: nicht sichtbar",
    'No translation for language "%1"': "Keine Übersetzung für die Sprache „%1“",
    "ROVIS desk: book recognition for the robot arm":
        "ROVIS-Schreibtisch: Bucherkennung für den Roboterarm",
    "Left camera": "Linke Kamera",
    "Right camera": "Rechte Kamera",
    "Books": "Bücher",
    "Simulated rig": "Simulierter Kamerakopf",
    "Thresholds": "Schwellen",
    "Quality surface": "Gütefläche",
    "Desk in 3D": "Schreibtisch in 3D",
    "Log": "Protokoll",
    "Reset 3D view (R)": "3D-Ansicht zurücksetzen (R)",
    "ROI and marker": "ROI und Marker",
    "Canny edges": "Canny-Kanten",
    "Hough lines": "Hough-Geraden",
    "Book candidates": "Buchkandidaten",
    "Single switch (start scanning / fetch)": "Einzeltaster (Abtasten starten / holen)",
    "High contrast": "Hoher Kontrast",
    "Reset 3D view": "3D-Ansicht zurücksetzen",
    "New scene": "Neue Szene",
    "Closed loop": "Geschlossener Regelkreis",
    "Quit": "Beenden",
    "&Selection": "&Auswahl",
    "&View": "A&nsicht",
    "&Rig": "&Kamerakopf",
    "&Language": "&Sprache",
    "Light: %1 lx": "Licht: %1 lx",
    "Head: pan %1 deg, tilt %2 deg%3": "Kopf: Schwenk %1 Grad, Neigung %2 Grad%3",
    ", searching for the marker": ", sucht den Marker",
    ", moving": ", bewegt sich",
    "Scene %1": "Szene %1",
    "Illuminance of the simulated desk": "Beleuchtungsstärke des simulierten Schreibtischs",
    "Pan": "Schwenk",
    "Tilt": "Neigung",
    "Head home": "Kopf in Grundstellung",
    "Search for the marker when it is lost": "Marker suchen, wenn er verloren ist",
    "Desk marker out of view: searching with the head":
        "Schreibtischmarker nicht sichtbar: Suche mit dem Kopf",
    "Desk marker found": "Schreibtischmarker gefunden",
    "Live camera: %1 (both images side by side)": "Live-Kamera: %1 (beide Bilder nebeneinander)",
    "Live camera: %1 and %2": "Live-Kamera: %1 und %2",
    "Replaying the recorded pairs in %1": "Wiedergabe der aufgenommenen Paare in %1",
    "Simulated rig": "Simulierter Aufbau",
    "Quality surface: %1": "Gütefläche: %1",
    "New scene %1": "Neue Szene %1",
    "Click to set the thresholds there": "Klicken setzt die Schwellen auf diesen Punkt",
    "Quality surface y(T_H, T_HG): computing...": "Gütefläche y(T_H, T_HG): wird berechnet ...",
    "y(T_H, T_HG), max %1 at (%2, %3), %4 ms": "y(T_H, T_HG), Maximum %1 bei (%2, %3), %4 ms",
    "Canny threshold T_H": "Canny-Schwelle T_H",
    "Hough threshold T_HG": "Hough-Schwelle T_HG",
    "Thresholds T_H = %1 (T_L = %2), T_HG = %3": "Schwellen T_H = %1 (T_L = %2), T_HG = %3",
    "Controller: y = %1, %2 evaluations, %3": "Regler: y = %1, %2 Auswertungen, %3",
    "converged": "konvergiert",
    "stopped at the limit": "an der Grenze angehalten",
    "Open loop (manual thresholds)": "Offener Regelkreis (Schwellen von Hand)",
    "Processing: %1 ms per stereo pair": "Verarbeitung: %1 ms je Stereopaar",
    "Canny T_H": "Canny T_H",
    "Hough T_HG": "Hough T_HG",
    "Closed loop (the controller chooses the thresholds)":
        "Geschlossener Regelkreis (der Regler wählt die Schwellen)",
    "Waiting for the first stereo pair...": "Warte auf das erste Stereopaar ...",
}

def main(path):
    tree = ET.parse(path)
    missing = []
    for ctx in tree.getroot().iter("context"):
        name = ctx.find("name")
        if "::" not in name.text:
            name.text = "rovis::ui::" + name.text
        for msg in ctx.iter("message"):
            src = msg.find("source").text
            tr = msg.find("translation")
            if src not in DE:
                missing.append(src)
                continue
            tr.text = DE[src]
            tr.attrib.pop("type", None)
    if missing:
        sys.exit("no German for: " + "; ".join(missing))
    tree.write(path, encoding="utf-8", xml_declaration=True)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    with open(path, "w", encoding="utf-8") as f:
        f.write(text.replace("<?xml version='1.0' encoding='utf-8'?>",
                             '<?xml version="1.0" encoding="utf-8"?>\n<!DOCTYPE TS>'))

if __name__ == "__main__":
    main(sys.argv[1])
