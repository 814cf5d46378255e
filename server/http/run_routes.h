// The handlers of the compute routes and of /v1/runs (http_routes.h declares where each is
// served): a compute request through api/ and the RunService, and a stored run as JSON, PNG or
// CSV. Routes and their documentation are in routes.cc.
#pragma once

#include <httplib.h>

#include "http_routes.h"

namespace srblab::server {

// GET /v1/runs paging (docs/API.md "Limits").
inline constexpr int kDefaultListLimit = 20;
inline constexpr int kMaxListLimit = 100;

void Compute(ServerContext& ctx, const Route& route, const httplib::Request& req,
             httplib::Response& res);
void ListRuns(ServerContext& ctx, const Route& route, const httplib::Request& req,
              httplib::Response& res);
void GetRun(ServerContext& ctx, const Route& route, const httplib::Request& req,
            httplib::Response& res);
void CancelRun(ServerContext& ctx, const Route& route, const httplib::Request& req,
               httplib::Response& res);
void PinRun(ServerContext& ctx, const Route& route, const httplib::Request& req,
            httplib::Response& res);
void UnpinRun(ServerContext& ctx, const Route& route, const httplib::Request& req,
              httplib::Response& res);
void GetPlot(ServerContext& ctx, const Route& route, const httplib::Request& req,
             httplib::Response& res);
void GetArchive(ServerContext& ctx, const Route& route, const httplib::Request& req,
                httplib::Response& res);
void GetAudio(ServerContext& ctx, const Route& route, const httplib::Request& req,
              httplib::Response& res);
void GetTable(ServerContext& ctx, const Route& route, const httplib::Request& req,
              httplib::Response& res);

// The ExampleValues (http_routes.h) from api::ComputeRoutes() and the catalog; computes the
// example run once to learn the names of its tables. @throws api::ApiError if an example is
// refused (a defect in its declaration).
ExampleValues ComputeExampleValues();

}  // namespace srblab::server
