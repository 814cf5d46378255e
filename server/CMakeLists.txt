# server/: five rooms, each its own library; target_link_libraries states who may use whom, and
# nothing links upwards (docs/DESIGN.md "The rooms of server/"):
#
#   store  srblab::store  the run store (SQLite, PostgreSQL), stored results     api
#   jobs   srblab::jobs   job pool, run service, stage timing                    store
#   web    srblab::web    every HTML page, the assets, the forms                 api
#   http   srblab::http   gate, routes, handlers, OpenAPI, metrics, plot PNGs    jobs, web
#   cli    srblab::cli    main, serve, run, dataset shards; the srblab binary    http
#
# Every room keeps the namespace srblab::server; its public headers are srblab/<room>/*.h under
# <room>/include, everything else is private to it.
add_subdirectory(store)
add_subdirectory(jobs)
add_subdirectory(web)
add_subdirectory(http)
add_subdirectory(cli)
