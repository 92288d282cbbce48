<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE" sourcelanguage="en">
<context>
    <name>rovis::ui::BookList</name>
    <message>
        <source>Book</source>
        <translation>Buch</translation>
    </message>
    <message>
        <source>X [mm]</source>
        <translation>X [mm]</translation>
    </message>
    <message>
        <source>Y [mm]</source>
        <translation>Y [mm]</translation>
    </message>
    <message>
        <source>Z [mm]</source>
        <translation>Z [mm]</translation>
    </message>
    <message>
        <source>Psi [deg]</source>
        <translation>Psi [Grad]</translation>
    </message>
    <message>
        <source>Confidence</source>
        <translation>Konfidenz</translation>
    </message>
</context>
<context>
    <name>rovis::ui::FetchPanel</name>
    <message>
        <source>No book selected. N: next book, P: previous book, Space: scanning mode.</source>
        <translation>Kein Buch ausgewählt. N: nächstes Buch, P: vorheriges Buch, Leertaste: Abtastmodus.</translation>
    </message>
    <message>
        <source>Book %1 at (%2, %3, %4) mm, Psi %5 deg, lies under another book, which the arm must move first. Enter: fetch it, Esc: cancel.</source>
        <translation>Buch %1 bei (%2, %3, %4) mm, Psi %5 Grad, liegt unter einem anderen Buch, das der Arm zuerst wegnehmen muss. Eingabe: holen, Esc: abbrechen.</translation>
    </message>
    <message>
        <source>Book %1 at (%2, %3, %4) mm, Psi %5 deg. Enter: fetch it, Esc: cancel.</source>
        <translation>Buch %1 bei (%2, %3, %4) mm, Psi %5 Grad. Eingabe: holen, Esc: abbrechen.</translation>
    </message>
    <message>
        <source>Fetch this book</source>
        <translation>Dieses Buch holen</translation>
    </message>
    <message>
        <source>Previous book</source>
        <translation>Vorheriges Buch</translation>
    </message>
    <message>
        <source>Next book</source>
        <translation>Nächstes Buch</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Scanning mode</source>
        <translation>Abtastmodus</translation>
    </message>
</context>
<context>
    <name>rovis::ui::ImageView</name>
    <message>
        <source>marker %1</source>
        <translation>Marker %1</translation>
    </message>
    <message>
        <source>cover part</source>
        <translation>Teil eines Einbands</translation>
    </message>
    <message>
        <source>Book %1</source>
        <translation>Buch %1</translation>
    </message>
</context>
<context>
    <name>rovis::ui::MainWindow</name>
    <message>
        <source>Thresholds set on the surface: T_H = %1, T_HG = %2</source>
        <translation>Schwellen auf der Fläche gesetzt: T_H = %1, T_HG = %2</translation>
    </message>
    <message>
        <source>Scanning mode on: press Space to fetch the highlighted book</source>
        <translation>Abtastmodus an: Leertaste holt das hervorgehobene Buch</translation>
    </message>
    <message>
        <source>Scanning mode off</source>
        <translation>Abtastmodus aus</translation>
    </message>
    <message>
        <source>Fetch request sent to the arm: book %1 at (%2, %3, %4) mm, Psi %5 deg</source>
        <translation>Auftrag an den Arm gesendet: Buch %1 bei (%2, %3, %4) mm, Psi %5 Grad</translation>
    </message>
    <message>
        <source>Selection cancelled</source>
        <translation>Auswahl abgebrochen</translation>
    </message>
    <message>
        <source>No book selected: press N for the next book</source>
        <translation>Kein Buch ausgewählt: N wählt das nächste Buch</translation>
    </message>
    <message>
        <source>Live view: %1 fps, results: %2 fps</source>
        <translation>Livebild: %1 B/s, Ergebnisse: %2 B/s</translation>
    </message>
    <message>
        <source>Processing: %1 ms</source>
        <translation>Verarbeitung: %1 ms</translation>
    </message>
    <message>
        <source>Dropped frames: %1</source>
        <translation>Verworfene Bilder: %1</translation>
    </message>
    <message>
        <source>Marker: in view</source>
        <translation>Marker: sichtbar</translation>
    </message>
    <message>
        <source>Marker: not in view, desk measured in stereo</source>
        <translation>Marker: nicht sichtbar, Tisch aus Stereo vermessen</translation>
    </message>
    <message>
        <source>Marker: searching</source>
        <translation>Marker: wird gesucht</translation>
    </message>
    <message>
        <source>Marker: not in view</source>
        <translation>Marker: nicht sichtbar</translation>
    </message>
    <message>
        <source>No translation for language "%1"</source>
        <translation>Keine Übersetzung für die Sprache „%1“</translation>
    </message>
    <message>
        <source>ROVIS desk: book recognition for the robot arm</source>
        <translation>ROVIS-Schreibtisch: Bucherkennung für den Roboterarm</translation>
    </message>
    <message>
        <source>Left camera</source>
        <translation>Linke Kamera</translation>
    </message>
    <message>
        <source>Right camera</source>
        <translation>Rechte Kamera</translation>
    </message>
    <message>
        <source>Books</source>
        <translation>Bücher</translation>
    </message>
    <message>
        <source>Simulated rig</source>
        <translation>Simulierter Aufbau</translation>
    </message>
    <message>
        <source>Thresholds</source>
        <translation>Schwellen</translation>
    </message>
    <message>
        <source>Quality surface</source>
        <translation>Gütefläche</translation>
    </message>
    <message>
        <source>Desk in 3D</source>
        <translation>Schreibtisch in 3D</translation>
    </message>
    <message>
        <source>Log</source>
        <translation>Protokoll</translation>
    </message>
    <message>
        <source>Reset 3D view (R)</source>
        <translation>3D-Ansicht zurücksetzen (R)</translation>
    </message>
    <message>
        <source>ROI and marker</source>
        <translation>ROI und Marker</translation>
    </message>
    <message>
        <source>Canny edges</source>
        <translation>Canny-Kanten</translation>
    </message>
    <message>
        <source>Hough lines</source>
        <translation>Hough-Geraden</translation>
    </message>
    <message>
        <source>Book candidates</source>
        <translation>Buchkandidaten</translation>
    </message>
    <message>
        <source>Next book</source>
        <translation>Nächstes Buch</translation>
    </message>
    <message>
        <source>Previous book</source>
        <translation>Vorheriges Buch</translation>
    </message>
    <message>
        <source>Fetch this book</source>
        <translation>Dieses Buch holen</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Scanning mode</source>
        <translation>Abtastmodus</translation>
    </message>
    <message>
        <source>Single switch (start scanning / fetch)</source>
        <translation>Einzeltaster (Abtasten starten / holen)</translation>
    </message>
    <message>
        <source>High contrast</source>
        <translation>Hoher Kontrast</translation>
    </message>
    <message>
        <source>Reset 3D view</source>
        <translation>3D-Ansicht zurücksetzen</translation>
    </message>
    <message>
        <source>New scene</source>
        <translation>Neue Szene</translation>
    </message>
    <message>
        <source>Closed loop</source>
        <translation>Geschlossener Regelkreis</translation>
    </message>
    <message>
        <source>Quit</source>
        <translation>Beenden</translation>
    </message>
    <message>
        <source>&amp;Selection</source>
        <translation>&amp;Auswahl</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>A&amp;nsicht</translation>
    </message>
    <message>
        <source>&amp;Rig</source>
        <translation>&amp;Kamerakopf</translation>
    </message>
    <message>
        <source>&amp;Language</source>
        <translation>&amp;Sprache</translation>
    </message>
</context>
<context>
    <name>rovis::ui::RigPanel</name>
    <message>
        <source>Light: %1 lx</source>
        <translation>Licht: %1 lx</translation>
    </message>
    <message>
        <source>Head: pan %1 deg, tilt %2 deg%3</source>
        <translation>Kopf: Schwenk %1 Grad, Neigung %2 Grad%3</translation>
    </message>
    <message>
        <source>, searching for the marker</source>
        <translation>, sucht den Marker</translation>
    </message>
    <message>
        <source>, moving</source>
        <translation>, bewegt sich</translation>
    </message>
    <message>
        <source>Scene %1</source>
        <translation>Szene %1</translation>
    </message>
    <message>
        <source>Illuminance of the simulated desk</source>
        <translation>Beleuchtungsstärke des simulierten Schreibtischs</translation>
    </message>
    <message>
        <source>Pan</source>
        <translation>Schwenk</translation>
    </message>
    <message>
        <source>Tilt</source>
        <translation>Neigung</translation>
    </message>
    <message>
        <source>New scene</source>
        <translation>Neue Szene</translation>
    </message>
    <message>
        <source>Head home</source>
        <translation>Kopf in Grundstellung</translation>
    </message>
    <message>
        <source>Search for the marker when it is lost</source>
        <translation>Marker suchen, wenn er verloren ist</translation>
    </message>
</context>
<context>
    <name>rovis::ui::RigSession</name>
    <message>
        <source>Desk marker out of view: searching with the head</source>
        <translation>Schreibtischmarker nicht sichtbar: Suche mit dem Kopf</translation>
    </message>
    <message>
        <source>Desk marker found</source>
        <translation>Schreibtischmarker gefunden</translation>
    </message>
    <message>
        <source>Live camera: %1 (both images side by side)</source>
        <translation>Live-Kamera: %1 (beide Bilder nebeneinander)</translation>
    </message>
    <message>
        <source>Live camera: %1 and %2</source>
        <translation>Live-Kamera: %1 und %2</translation>
    </message>
    <message>
        <source>Replaying the recorded pairs in %1</source>
        <translation>Wiedergabe der aufgenommenen Paare in %1</translation>
    </message>
    <message>
        <source>Simulated rig</source>
        <translation>Simulierter Aufbau</translation>
    </message>
    <message>
        <source>Quality surface: %1</source>
        <translation>Gütefläche: %1</translation>
    </message>
    <message>
        <source>New scene %1</source>
        <translation>Neue Szene %1</translation>
    </message>
</context>
<context>
    <name>rovis::ui::SurfaceView</name>
    <message>
        <source>Click to set the thresholds there</source>
        <translation>Klicken setzt die Schwellen auf diesen Punkt</translation>
    </message>
    <message>
        <source>Quality surface y(T_H, T_HG): computing...</source>
        <translation>Gütefläche y(T_H, T_HG): wird berechnet ...</translation>
    </message>
    <message>
        <source>y(T_H, T_HG), max %1 at (%2, %3), %4 ms</source>
        <translation>y(T_H, T_HG), Maximum %1 bei (%2, %3), %4 ms</translation>
    </message>
    <message>
        <source>Canny threshold T_H</source>
        <translation>Canny-Schwelle T_H</translation>
    </message>
    <message>
        <source>Hough threshold T_HG</source>
        <translation>Hough-Schwelle T_HG</translation>
    </message>
</context>
<context>
    <name>rovis::ui::ThresholdPanel</name>
    <message>
        <source>Thresholds T_H = %1 (T_L = %2), T_HG = %3</source>
        <translation>Schwellen T_H = %1 (T_L = %2), T_HG = %3</translation>
    </message>
    <message>
        <source>Controller: y = %1, %2 evaluations, %3</source>
        <translation>Regler: y = %1, %2 Auswertungen, %3</translation>
    </message>
    <message>
        <source>converged</source>
        <translation>konvergiert</translation>
    </message>
    <message>
        <source>stopped at the limit</source>
        <translation>an der Grenze angehalten</translation>
    </message>
    <message>
        <source>Open loop (manual thresholds)</source>
        <translation>Offener Regelkreis (Schwellen von Hand)</translation>
    </message>
    <message>
        <source>Processing: %1 ms per stereo pair</source>
        <translation>Verarbeitung: %1 ms je Stereopaar</translation>
    </message>
    <message>
        <source>Canny T_H</source>
        <translation>Canny T_H</translation>
    </message>
    <message>
        <source>Hough T_HG</source>
        <translation>Hough T_HG</translation>
    </message>
    <message>
        <source>Canny threshold T_H</source>
        <translation>Canny-Schwelle T_H</translation>
    </message>
    <message>
        <source>Hough threshold T_HG</source>
        <translation>Hough-Schwelle T_HG</translation>
    </message>
    <message>
        <source>Closed loop (the controller chooses the thresholds)</source>
        <translation>Geschlossener Regelkreis (der Regler wählt die Schwellen)</translation>
    </message>
    <message>
        <source>Waiting for the first stereo pair...</source>
        <translation>Warte auf das erste Stereopaar ...</translation>
    </message>
</context>
</TS>