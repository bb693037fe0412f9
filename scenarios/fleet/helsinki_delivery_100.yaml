# A 100-drone delivery fleet over the real map of central Helsinki (OpenStreetMap 2019,
# data/cities/helsinki_center_2019.osm.pbf, (c) OpenStreetMap contributors, ODbL): DJI
# S1000s leave nine squares and parks (sites in latitude/longitude), each for a seeded
# other site, cruising at a seeded 80-110 m AGL (the tallest building of the extract,
# the cathedral's dome, is 70 m), at 10 m/s, and land there. Every vehicle flies on its own
# navigation suite (IMU, barometer, magnetometer, a GPS + Galileo receiver whose satellites
# the real buildings block and reflect, the INS/GNSS EKF). The squares are the drones'
# pads, so no cars or pedestrians (the default scenario has them). Arrivals land on the
# destination's pads in turn. The separation monitor counts losses of well clear and NMACs.
#
#   ./build/bin/canyon run scenarios/fleet/helsinki_delivery_100.yaml --out out/helsinki_delivery
#   ./build/bin/canyon plot out/helsinki_delivery     # fleet_tracks.png over the city
#   ./build/bin/canyon world data/cities/helsinki_center_2019.osm.pbf --origin 60.1699,24.9384,20 --gltf out/helsinki.glb
#
# (the last exports the city in this scenario's local frame, so the tracks overlay it).
include:
  - ../fragments/desktop_sim.yaml
  - ../fragments/s1000_vehicle.yaml
  - ../fragments/s1000_flight_system.yaml
  - ../fragments/s1000_fms.yaml
  - ../fragments/s1000_navigation.yaml
scenario:
  name: helsinki_delivery_100
  description: 100 S1000 deliveries between squares of central Helsinki (OSM), each on its own INS/GNSS
  duration_s: 420.0
  workers: 2
world:
  # The origin stays the desktop fragment's (60.1699 N, 24.9384 E, 20 m), inside the map.
  city: {source: data/cities/helsinki_center_2019.osm.pbf}
templates:
  s1000:
    connections:
      fms.sensors: nav.sensors   # the FMS flies on the estimate too
# Open squares and parks of the extract (checked against the OSM footprints: none inside a
# building; the nearest building 10 to 170 m away).
sites:
  railway_square: {latitude_deg: 60.17105, longitude_deg: 24.94450}   # Rautatientori
  senate_square:  {latitude_deg: 60.16947, longitude_deg: 24.95233}   # Senaatintori
  market_square:  {latitude_deg: 60.16750, longitude_deg: 24.95250}   # Kauppatori
  esplanadi:      {latitude_deg: 60.16750, longitude_deg: 24.94600}   # Esplanadi park
  kaisaniemi:     {latitude_deg: 60.17450, longitude_deg: 24.94700}   # Kaisaniemi park
  hakasalmi:      {latitude_deg: 60.17600, longitude_deg: 24.93700}   # Hakasalmi park
  narinkka:       {latitude_deg: 60.16900, longitude_deg: 24.93250}   # Narinkkatori, Kamppi
  kolmikulma:     {latitude_deg: 60.16540, longitude_deg: 24.93980}   # Kolmikulma park
  sinebrychoff:   {latitude_deg: 60.16300, longitude_deg: 24.93400}   # Sinebrychoff park
fleets:
  delivery:
    template: s1000
    count: 100
    name_prefix: d
    placement: {sites: {per_site: 12, spacing_m: 4.0}}
    departure_interval_s: 5.0
    missions: {origin_destination: {cruise_agl_m: [80.0, 110.0], speed_mps: 10.0}}
separation: {rate_hz: 10}
tracks: {rate_hz: 1}
